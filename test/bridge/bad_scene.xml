<!-- Deliberately broken MJCF (unclosed element, unknown attribute): the world must say so
     clearly and not crash. Used by test/world_bridge_bad_input.test. -->
<mujoco model="broken">
  <worldbody>
    <body name="firefly1" pos="0 0 1" bogus_attribute="1">
      <freejoint/>
      <geom type="sphere" size="0.1"
  </worldbody>
</mujoco>

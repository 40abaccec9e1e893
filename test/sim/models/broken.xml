<mujoco model="broken">
  <worldbody>
    <body name="firefly1">
      <geom type="sphere" size="0.1"
  </worldbody>
</mujoco>

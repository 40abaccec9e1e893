<!-- Test scene: a Firefly hovering with a 0.4 kg weight on a 0.6 m nylon wire (the `wire`
     class: a soft length limit) from its bottom. The weight starts 2 cm above taut: it drops,
     the wire snaps taut and the weight bounces on it before it hangs still. Test-only. -->
<mujoco model="hanging_weight">
  <include file="../../../sim/models/common.xml"/>
  <include file="../../../sim/models/firefly.xml"/>
  <worldbody>
    <body name="firefly1" pos="0 0 2" childclass="firefly">
      <freejoint name="firefly1_joint"/>
      <inertial pos="0 0 0" mass="1.53" diaginertia="0.0347563 0.0458929 0.0806"/>
      <geom name="firefly1_collision" class="firefly_collision"/>
      <site name="firefly1_bottom" class="firefly_bottom"/>
    </body>
    <body name="weight" pos="0 0 1.37">
      <freejoint name="weight_joint"/>
      <inertial pos="0 0 0" mass="0.4" diaginertia="0.0002 0.0002 0.0002"/>
      <geom type="sphere" size="0.03" contype="0" conaffinity="0"/>
      <site name="weight_eye" size="0.01"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="hang_wire" class="wire" range="0 0.6">
      <site site="firefly1_bottom"/>
      <site site="weight_eye"/>
    </spatial>
  </tendon>
</mujoco>

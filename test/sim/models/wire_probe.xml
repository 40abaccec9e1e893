<!-- Test scene: a Firefly held by a wire to a mocap "hook" (known tension direction), and a
     point-like payload hanging from a mocap "crane" (known weight). Test-only. -->
<mujoco model="wire_probe">
  <include file="../../../sim/models/common.xml"/>
  <include file="../../../sim/models/firefly.xml"/>
  <worldbody>
    <body name="firefly1" pos="0 0 2" childclass="firefly">
      <freejoint name="firefly1_joint"/>
      <inertial pos="0 0 0" mass="1.53" diaginertia="0.0347563 0.0458929 0.0806"/>
      <geom name="firefly1_collision" class="firefly_collision"/>
      <site name="firefly1_bottom" class="firefly_bottom"/>
      <site name="firefly1_side" pos="0.1 0.05 -0.03"/>
    </body>
    <body name="hook" mocap="true" pos="0.9 0.3 1.5">
      <site name="hook_eye" size="0.01"/>
    </body>
    <body name="crane" mocap="true" pos="3 0 3">
      <site name="crane_eye" size="0.01"/>
    </body>
    <body name="weight" pos="3 0 2.2">
      <freejoint name="weight_joint"/>
      <inertial pos="0 0 0" mass="0.37" diaginertia="0.0002 0.0002 0.0002"/>
      <geom type="sphere" size="0.03" contype="0" conaffinity="0"/>
      <site name="weight_eye" size="0.01"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="probe_wire" class="wire" range="0 1.0">
      <site site="firefly1_side"/>
      <site site="hook_eye"/>
    </spatial>
    <spatial name="crane_wire" class="wire" range="0 0.81">
      <site site="crane_eye"/>
      <site site="weight_eye"/>
    </spatial>
  </tendon>
</mujoco>

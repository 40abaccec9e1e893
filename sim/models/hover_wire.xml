<!-- hover_wire: the force-sensor experiment (paper VI-B). One Firefly hovers at 1.6 m; a
     nylon wire runs from its bottom to a "hand" (a mocap body, i.e. scripted, not simulated)
     that an actor profile in config/scenes/hover_wire.yaml moves to pull in x, y and z. -->
<mujoco model="hover_wire">
  <include file="common.xml"/>
  <include file="firefly.xml"/>
  <worldbody>
    <body name="firefly1" pos="0 0 1.6" childclass="firefly">
      <freejoint name="firefly1_joint"/>
      <inertial pos="0 0 0" mass="1.53" diaginertia="0.0347563 0.0458929 0.0806"/>
      <geom name="firefly1_collision" class="firefly_collision"/>
      <geom class="firefly_hull"/>
      <geom class="firefly_arm" euler="0 0 30"/>
      <geom class="firefly_arm" euler="0 0 90"/>
      <geom class="firefly_arm" euler="0 0 150"/>
      <geom class="firefly_rotor_ccw" pos="0.18620 0.10750 0.03"/>
      <geom class="firefly_rotor_cw" pos="0.00000 0.21500 0.03"/>
      <geom class="firefly_rotor_ccw" pos="-0.18620 0.10750 0.03"/>
      <geom class="firefly_rotor_cw" pos="-0.18620 -0.10750 0.03"/>
      <geom class="firefly_rotor_ccw" pos="-0.00000 -0.21500 0.03"/>
      <geom class="firefly_rotor_cw" pos="0.18620 -0.10750 0.03"/>
      <site name="firefly1_bottom" class="firefly_bottom"/>
    </body>
    <body name="hand" mocap="true" pos="0 0 0.3">
      <geom type="sphere" size="0.04" material="hand" contype="0" conaffinity="0"/>
      <site name="hand_grip" size="0.01"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="wire" class="wire" range="0 1.3">
      <site site="firefly1_bottom"/>
      <site site="hand_grip"/>
    </spatial>
  </tendon>
</mujoco>

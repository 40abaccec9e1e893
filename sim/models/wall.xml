<!-- wall: the collision experiment (paper VI-C). A rigid wall, the plane y = -1.94 m facing
     +y; the vehicle starts 1.94 m from it. The wall's contact parameters (priority over the
     vehicle's) model the compliance of prop guards and wall together: at a 1.2 m/s impact the
     peak reaction is ~34.5 N, as measured in the paper (tested in test/sim). -->
<mujoco model="wall">
  <include file="common.xml"/>
  <include file="firefly.xml"/>
  <worldbody>
    <geom name="wall" type="plane" pos="0 -1.94 1.5" euler="-90 0 0" size="3 1.5 0.1"
          material="wall" priority="1" solref="0.1 1" solimp="0.9 0.95 0.001"
          friction="0.4 0.005 0.0001" condim="3"/>
    <body name="firefly1" pos="0 0 1.0" childclass="firefly">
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
  </worldbody>
</mujoco>

<!-- transport: collaborative transport (paper VI-E). Two Fireflies, 1.2 m apart, each with a
     1 m nylon wire from its bottom to one end of a 1.2 m, 370 g carton tube that rests on the
     floor at t = 0 (wires slack). firefly1 is the master, firefly2 the slave. -->
<mujoco model="transport">
  <include file="common.xml"/>
  <include file="firefly.xml"/>
  <worldbody>
    <body name="firefly1" pos="-0.6 0 1.06" childclass="firefly">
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
    <body name="firefly2" pos="0.6 0 1.06" childclass="firefly">
      <freejoint name="firefly2_joint"/>
      <inertial pos="0 0 0" mass="1.53" diaginertia="0.0347563 0.0458929 0.0806"/>
      <geom name="firefly2_collision" class="firefly_collision"/>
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
      <site name="firefly2_bottom" class="firefly_bottom"/>
    </body>
    <!-- Thin-walled carton tube, radius 0.04 m: I_axis = m r^2, I_perp = m (r^2/2 + L^2/12). -->
    <body name="payload" pos="0 0 0.04">
      <freejoint name="payload_joint"/>
      <inertial pos="0 0 0" mass="0.37" diaginertia="0.000592 0.044696 0.044696"/>
      <geom name="payload_tube" type="cylinder" size="0.04 0.6" euler="0 90 0"
            material="carton" contype="1" conaffinity="1" friction="0.8 0.005 0.0001"/>
      <site name="payload_end1" pos="-0.6 0 0.04"/>
      <site name="payload_end2" pos="0.6 0 0.04"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="wire1" class="wire" range="0 1.0">
      <site site="firefly1_bottom"/>
      <site site="payload_end1"/>
    </spatial>
    <spatial name="wire2" class="wire" range="0 1.0">
      <site site="firefly2_bottom"/>
      <site site="payload_end2"/>
    </spatial>
  </tendon>
</mujoco>

<!-- wall: the collision experiment (paper VI-C). A rigid wall, the plane y = -1.94 m facing
     +y; the vehicle starts 1.94 m from it. Its contact (priority over the vehicle's geoms, so
     these parameters decide) stands for a Firefly's polymer prop guard ring hitting a rigid,
     rigidly mounted wall (concrete or plasterboard on studs): the guard's compliance is the
     spring, its material losses the damper. A linear spring-damper derived from a measured
     multirotor-wall impact (Kumar et al., ACC 2025: restitution 0.44 at 0.91 m/s, peak normal
     force >= 25 N), with the Firefly's 1.53 kg (docs/scenarios.md, "The wall's contact from a
     material"):
       zeta = 0.311 (restitution of a Kelvin-Voigt contact that releases when its force is 0),
       K = 741.2 N/m, B = 20.94 N s/m; per kg (MuJoCo's direct solref is an acceleration law,
       aref = -K/m r - B/m v): solref = "-484.4 -13.69".
     solimp with dmin = dmax (0.99) keeps the impedance constant, so MuJoCo's K/dmax^2, B/dmax
     scaling cancels exactly (constrained acceleration -K/m r - B/m v + 0.01 a0). Tested in
     test/sim/test_world_physics.cpp (restitution and peak of a free 1.53 kg body at 0.91 m/s).
     The paper's 34.5 N at 1.2 m/s is an outcome of the scenario, not a target. -->
<mujoco model="wall">
  <include file="common.xml"/>
  <include file="firefly.xml"/>
  <worldbody>
    <geom name="wall" type="plane" pos="0 -1.94 1.5" euler="-90 0 0" size="3 1.5 0.1"
          material="wall" priority="1" solref="-484.4 -13.69" solimp="0.99 0.99 0.001"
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

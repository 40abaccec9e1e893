<!-- Force-sensor experiment (paper VI-B, Fig. 5, Table I), closed loop in the MuJoCo world: one
     Firefly hovers at 1.6 m on the LinearMpc (admittance off), VI state-estimate stand-in; a
     nylon wire from its bottom is pulled by a scripted hand (scene hover_wire: down in z, then
     sideways in x and in y). The hand prescribes a position, so the applied force is read from
     ground truth (/ground_truth/<mav>/external_wrench) and compared with the ForceEstimator's
     external_wrench. Ends by itself and writes OUT_DIR/metrics.json (rms_fx, rms_fy, rms_fz
     [N], ...), OUT_DIR/force_accuracy.csv, OUT_DIR/force_accuracy.png and the bag.
       roslaunch passive_force_control sim_force_accuracy.launch out_dir:=/tmp/fa seed:=3
     The world is loaded by the driver only once the recorder and the vehicle stack are up. -->
<launch>
  <arg name="out_dir" default="$(find passive_force_control)/out/force_accuracy"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="vi" doc="state estimate stand-in: vi (paper) or mocap"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 4.0)" doc="lockstep pacing (results do not depend on it); above ~5 the bag recorder drops messages (estimate_coverage)"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/hover_wire_periodic.yaml" doc="scene: vehicle start, wire, hand profile (repeating: the driver measures the first cycle after the recorder is up)"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/force_accuracy.yaml"/>
  <arg name="hover_position" default="[0.0, 0.0, 1.6]" doc="MPC reference (world, m)"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7691?ttl=0" doc="own port: runs in parallel with other scenarios"/>
  <arg name="shutdown_at_end" default="true" doc="false: the driver's end does not end the launch (rostest)"/>
  <arg name="mav_name" default="firefly1"/>

  <!-- Model mismatch and scene overrides (world.launch; empty keeps the scene's): sweeps vary these. -->
  <arg name="mismatch" default=""/>
  <arg name="mismatch_mass" default=""/>
  <arg name="mismatch_inertia" default=""/>
  <arg name="mismatch_thrust_constant" default=""/>
  <arg name="wire_length" default=""/>
  <!-- The driver loads the world nodelet once the recorder and the vehicle stack are up. -->
  <include file="$(find passive_force_control)/launch/world.launch">
    <arg name="mismatch" value="$(arg mismatch)"/>
    <arg name="mismatch_mass" value="$(arg mismatch_mass)"/>
    <arg name="mismatch_inertia" value="$(arg mismatch_inertia)"/>
    <arg name="mismatch_thrust_constant" value="$(arg mismatch_thrust_constant)"/>
    <arg name="wire_length" value="$(arg wire_length)"/>
    <arg name="load" value="false"/>
    <arg name="world_config" value="$(arg world_config)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="master"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="with_admittance" value="false"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
  </include>

  <include file="$(find passive_force_control)/launch/include/recorder.launch.xml">
    <arg name="name" value="force_accuracy"/>
    <arg name="out_dir" value="$(arg out_dir)"/>
    <arg name="topics" value="
      /ground_truth/$(arg mav_name)/odometry /ground_truth/$(arg mav_name)/external_wrench
      /ground_truth/wire_tensions /$(arg mav_name)/external_wrench /$(arg mav_name)/odometry"/>
  </include>

  <node pkg="passive_force_control" type="scenario_force_accuracy.py" name="force_accuracy_driver"
        output="screen" required="$(arg shutdown_at_end)">
    <rosparam command="load" file="$(arg scenario_config)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="world_config" value="$(arg world_config)"/>
    <rosparam param="hover_position" subst_value="true">$(arg hover_position)</rosparam>
  </node>
</launch>

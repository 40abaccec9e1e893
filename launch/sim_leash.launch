<!-- Drone on a leash (paper VI-D), closed loop in the MuJoCo world: one Firefly with
     the full stack (HardwareBridge, ForceEstimator, AdmittanceController with k = 0 on every
     axis, LinearMpc); a scripted hand drags it by a 1 m string 2 m along x and 1 m along y at
     walking pace, stops and lets the string go slack. Ends by itself and writes
     OUT_DIR/metrics.json (follow_rms_m, displacement_error_m, drift_after_release_m, ...),
     OUT_DIR/leash.csv, OUT_DIR/leash.png (and the flight logs world.bag, MAV.bag it measured them from).
       roslaunch passive_force_control sim_leash.launch out_dir:=/tmp/leash seed:=3 estimator:=vi
     The hand's path and timing are the scene's (world_config); the driver reads them from it.
     The world runs in lockstep as fast as the stack allows; the driver loads the world nodelet
     only once the vehicle stack is up, so no second of the run is missed. -->
<launch>
  <arg name="out_dir" default="$(find passive_force_control)/out/leash"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="vi" doc="state estimate stand-in: vi or mocap"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)" doc="pacing of the lockstep world; 0: as fast as the whole-chain lockstep allows (results are the same)"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/leash_drag.yaml"/>
  <arg name="hover_position" default="[0.0, 0.0, 1.6]" doc="desired pose of the vehicle (world, m)"/>
  <arg name="observe_after_release" default="30.0" doc="s after the release over which drift is measured"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7671?ttl=0" doc="own port: runs in parallel with other scenarios"/>
  <arg name="shutdown_at_end" default="true" doc="false: the driver's end does not end the launch (rostest)"/>
  <arg name="mav_name" default="firefly1"/>
  <arg name="config_dir" default="$(find passive_force_control)/config" doc="the stack's configuration folder (base files and overlays, docs/parameters.md)"/>

  <!-- Model mismatch and scene overrides (world.launch; empty keeps the scene's): sweeps vary these. -->
  <arg name="mismatch" default=""/>
  <arg name="mismatch_mass" default=""/>
  <arg name="mismatch_inertia" default=""/>
  <arg name="mismatch_thrust_constant" default=""/>
  <arg name="wire_length" default=""/>
  <!-- The driver loads the world nodelet once the vehicle stack is up. -->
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
    <arg name="record_bag" value="$(arg out_dir)/world.bag"/>
    <arg name="record_topics" value="/ground_truth/wire_tensions:std_msgs/Float64MultiArray
      /ground_truth/$(arg mav_name)/odometry:nav_msgs/Odometry
      /ground_truth/$(arg mav_name)/external_wrench:geometry_msgs/WrenchStamped"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <!-- The default stack with the leash role; the MPC's observer stays on: while the admittance
         is engaged the MPC takes its force as known (docs/control_design.md). -->
    <arg name="role" value="leash"/>
    <arg name="config_dir" value="$(arg config_dir)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <arg name="wait_for_first_reference" value="true"/>
  </include>


  <node pkg="passive_force_control" type="scenario_leash.py" name="leash_driver" output="screen"
        required="$(arg shutdown_at_end)">
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="world_config" value="$(arg world_config)"/>
    <rosparam param="hover_position" subst_value="true">$(arg hover_position)</rosparam>
    <param name="observe_after_release" value="$(arg observe_after_release)"/>
  </node>
</launch>

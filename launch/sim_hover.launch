<!-- Linear MPC closed loop in the MuJoCo world: take off, hover at 1.6 m, a 1 m step in x, a
     2 N side pull; ends by itself and writes out_dir/metrics.json, sim_hover.csv, sim_hover.png
     (and the flight logs world.bag, MAV.bag it measured them from).
       roslaunch passive_force_control sim_hover.launch out_dir:=/tmp/hover seed:=3 estimator:=vi
     The world (own manager, lockstep, /clock) and one vehicle manager (HardwareBridge,
     ForceEstimator, LinearMpc; no admittance) talk over LCM. The driver loads the world once the
     stack is up and sends the whole planned reference_trajectory before the first step (the
     MPC answers no step before it), so results do not depend on wall-clock timing. -->
<launch>
  <arg name="out_dir" default="$(env PWD)/out/sim_hover"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="mocap" doc="mocap | vi"/>
  <arg name="rviz" default="false"/>
  <arg name="mav_name" default="firefly1"/>
  <arg name="scene" default="mpc_hover" doc="config/scenes/SCENE.yaml: vehicle start and the pull (force actor)"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/$(arg scene).yaml"/>
  <arg name="disturbance" default="observer" doc="offset-free source: observer | external_wrench | none"/>
  <arg name="with_estimator" default="true" doc="ForceEstimator (needed for disturbance:=external_wrench)"/>
  <arg name="hover_height" default="1.6"/>
  <arg name="step_size" default="1.0"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="required" default="true" doc="the driver ending ends the launch (false under rostest)"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)"
       doc="lockstep pacing: results do not depend on it; 0 = as fast as the lockstep allows"/>

  <!-- Model mismatch and scene overrides (world.launch; empty keeps the scene's): sweeps vary these. -->
  <arg name="mismatch" default=""/>
  <arg name="mismatch_mass" default=""/>
  <arg name="mismatch_inertia" default=""/>
  <arg name="mismatch_thrust_constant" default=""/>
  <arg name="wire_length" default=""/>
  <!-- One injected fault (docs/faults.md); empty = the scene's faults only. -->
  <arg name="fault" default=""/>
  <arg name="fault_start" default=""/>
  <arg name="fault_duration" default=""/>
  <arg name="fault_magnitude" default=""/>
  <arg name="fault_target" default=""/>
  <arg name="stack_restart_signal" default="INT" doc="how stack_restart stops the manager: INT (a clean stop, its nodelets unload) or KILL (a crash: the flight log is recovered from BAG.active)"/>
  <arg name="fault_only" default="false" doc="end the run at the fault's evaluation end (no step, no pull)"/>
  <arg name="fault_recovery_window" default="4.0" doc="s after the fault's end in which it must recover"/>
  <arg name="respawn" default="$(eval fault == 'stack_restart')" doc="the vehicle manager respawns (stack_restart; a scene YAML with one needs respawn:=true)"/>
  <!-- The driver loads the world nodelet once the vehicle stack is up and connected to it. -->
  <include file="$(find passive_force_control)/launch/world.launch">
    <arg name="load" value="false"/>
    <arg name="mismatch" value="$(arg mismatch)"/>
    <arg name="mismatch_mass" value="$(arg mismatch_mass)"/>
    <arg name="mismatch_inertia" value="$(arg mismatch_inertia)"/>
    <arg name="mismatch_thrust_constant" value="$(arg mismatch_thrust_constant)"/>
    <arg name="wire_length" value="$(arg wire_length)"/>
    <arg name="fault" value="$(arg fault)"/>
    <arg name="fault_start" value="$(arg fault_start)"/>
    <arg name="fault_duration" value="$(arg fault_duration)"/>
    <arg name="fault_magnitude" value="$(arg fault_magnitude)"/>
    <arg name="fault_target" value="$(arg fault_target)"/>
    <arg name="world_config" value="$(arg world_config)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="record_bag" value="$(arg out_dir)/world.bag"/>
    <arg name="checkpoint_file" value="$(arg out_dir)/world.checkpoint"/>
    <arg name="record_topics" value="/ground_truth/$(arg mav_name)/odometry:nav_msgs/Odometry
      /ground_truth/$(arg mav_name)/external_wrench:geometry_msgs/WrenchStamped"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="master"/>
    <arg name="with_admittance" value="false"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="with_estimator" value="$(arg with_estimator)"/>
    <arg name="mpc_disturbance_source" value="$(arg disturbance)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <arg name="wait_for_first_reference" value="true"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <node pkg="passive_force_control" type="scenario_hover.py" name="hover_driver"
        output="screen" required="$(arg required)">
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="world_config" value="$(arg world_config)"/>
    <param name="hover_height" value="$(arg hover_height)"/>
    <param name="step_size" value="$(arg step_size)"/>
    <param name="with_estimator" value="$(arg with_estimator)"/>
    <!-- The judge's view of the launch line's fault (docs/faults.md, outcome metrics). -->
    <param name="fault" type="str" value="$(arg fault)"/>
    <param name="fault_start" type="str" value="$(arg fault_start)"/>
    <param name="fault_duration" type="str" value="$(arg fault_duration)"/>
    <param name="fault_target" type="str" value="$(arg fault_target)"/>
    <param name="stack_restart_signal" type="str" value="$(arg stack_restart_signal)"/>
    <param name="fault_only" value="$(arg fault_only)"/>
    <param name="fault_recovery_window" value="$(arg fault_recovery_window)"/>
  </node>
</launch>

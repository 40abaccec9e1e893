<!-- Wall collision (paper VI-C, Fig. 6-7), closed loop in the MuJoCo world: one Firefly with the
     full stack (HardwareBridge, ForceEstimator, AdmittanceController with every axis disabled
     but collision safety on, LinearMpc), mocap stand-in. From the planned experiment_start (the
     FSM has engaged by then; the judge checks it) the vehicle flies at approach_speed toward the
     wall at y = -1.94 m; the impact drives the estimated |F| past the FSM's collision threshold
     and the FSM switches to its pre-stored safe position. Ends by itself; writes
     OUT_DIR/metrics.json (detection_latency_s: 1 kHz contact onset to the MPC's receipt of
     the safe reference; peak_force_N, safe_retreat_m, ...), OUT_DIR/wall_collision.csv, .png,
     wall_contact_1khz.csv and the flight logs world.bag (with the 1 kHz contact_wrench),
     MAV.bag it measured them from. The whole input is planned on sim time and sent before the
     world steps. The ForceEstimator flies the one vehicle configuration; estimator_tuning:=mocap_impact
     is a study knob (docs/scenarios.md, "Detection latency"), not the default.
       roslaunch passive_force_control sim_wall_collision.launch out_dir:=/tmp/wall seed:=3 -->
<launch>
  <arg name="out_dir" default="$(find passive_force_control)/out/wall_collision"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="mocap" doc="state estimate stand-in: mocap (paper) or vi"/>
  <arg name="estimator_tuning" default="none" doc="expert study knob: an extra ForceEstimator overlay config/estimator/NAME.yaml (e.g. mocap_impact, docs/scenarios.md); none: the one vehicle configuration"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)"
       doc="lockstep pacing: results do not depend on it; 0 = as fast as the whole-chain lockstep allows"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/wall_runup.yaml"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/wall_collision.yaml"/>
  <arg name="approach_speed" default="1.2" doc="m/s toward the wall"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7693?ttl=0" doc="own port: runs in parallel with other scenarios"/>
  <arg name="shutdown_at_end" default="true" doc="false: the driver's end does not end the launch (rostest)"/>
  <arg name="mav_name" default="firefly1"/>

  <!-- Model mismatch and scene overrides (world.launch; empty keeps the scene's): sweeps vary these. -->
  <arg name="mismatch" default=""/>
  <arg name="mismatch_mass" default=""/>
  <arg name="mismatch_inertia" default=""/>
  <arg name="mismatch_thrust_constant" default=""/>
  <!-- The driver loads the world nodelet once the vehicle stack is up and connected to it. -->
  <include file="$(find passive_force_control)/launch/world.launch">
    <arg name="mismatch" value="$(arg mismatch)"/>
    <arg name="mismatch_mass" value="$(arg mismatch_mass)"/>
    <arg name="mismatch_inertia" value="$(arg mismatch_inertia)"/>
    <arg name="mismatch_thrust_constant" value="$(arg mismatch_thrust_constant)"/>
    <arg name="load" value="false"/>
    <arg name="world_config" value="$(arg world_config)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="record_bag" value="$(arg out_dir)/world.bag"/>
    <arg name="record_topics" value="/ground_truth/$(arg mav_name)/odometry:nav_msgs/Odometry
      /ground_truth/$(arg mav_name)/external_wrench:geometry_msgs/WrenchStamped
      /ground_truth/$(arg mav_name)/contact_wrench:geometry_msgs/WrenchStamped"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <!-- The vehicle flies its trajectory as if alone (the master role: every axis disabled) with
         the one collision block of config/admittance.yaml. -->
    <arg name="role" value="master"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="estimator_tuning" value="$(arg estimator_tuning)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <arg name="wait_for_first_reference" value="true"/>
  </include>

  <node pkg="passive_force_control" type="scenario_wall_collision.py" name="wall_collision_driver"
        output="screen" required="$(arg shutdown_at_end)">
    <rosparam command="load" file="$(arg scenario_config)"/>
    <!-- Only for the plot (the threshold line); the FSM reads its own copy. -->
    <rosparam command="load" file="$(find passive_force_control)/config/admittance.yaml"
              ns="admittance_config"/>
    <param name="approach_speed" value="$(arg approach_speed)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
  </node>
</launch>

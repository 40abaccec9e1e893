<!-- Landing detection and auto-disengagement (paper V-D), closed loop in the MuJoCo world: one
     Firefly with the full stack (HardwareBridge, ForceEstimator, AdmittanceController in the
     master role: every axis disabled; LinearMpc), mocap stand-in. From the planned
     experiment_start (the FSM has engaged by itself by then; the judge checks it) it descends
     to below the floor; on the ground the estimated F_z exceeds F_bar and after T_landing the
     FSM disengages (IDLE) and restores the offset. Ends by itself; writes OUT_DIR/metrics.json
     (disengage_delay_s, reference_drift_m, ...), OUT_DIR/landing.csv, OUT_DIR/landing.png and
     the flight logs world.bag, MAV.bag it measured them from. The whole input is planned on
     sim time and sent before the world steps.
       roslaunch passive_force_control sim_landing.launch out_dir:=/tmp/landing seed:=3 -->
<launch>
  <arg name="out_dir" default="$(find passive_force_control)/out/landing"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="mocap" doc="state estimate stand-in: mocap or vi (vi: the estimate reaches F_bar ~0.1 s later, docs/scenarios.md)"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)"
       doc="lockstep pacing: results do not depend on it; 0 = as fast as the whole-chain lockstep allows"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/landing_pad.yaml"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/landing.yaml"/>
  <arg name="descent_speed" default="0.5" doc="m/s"/>
  <arg name="landing_target_z" default="-0.55" doc="m, end of the descent (below the floor)"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7695?ttl=0" doc="own port: runs in parallel with other scenarios"/>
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
      /ground_truth/$(arg mav_name)/external_wrench:geometry_msgs/WrenchStamped"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <!-- A vehicle that lands where it is sent: the master role (every axis disabled, as the
         master and the wall run fly), the one landing block of config/admittance.yaml. -->
    <arg name="role" value="master"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <arg name="wait_for_first_reference" value="true"/>
  </include>

  <node pkg="passive_force_control" type="scenario_landing.py" name="landing_driver"
        output="screen" required="$(arg shutdown_at_end)">
    <rosparam command="load" file="$(arg scenario_config)"/>
    <param name="descent_speed" value="$(arg descent_speed)"/>
    <param name="landing_target_z" value="$(arg landing_target_z)"/>
    <!-- F_bar and T_landing: the landing block of the one admittance base file. -->
    <param name="admittance_config" value="$(find passive_force_control)/config/admittance.yaml"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
  </node>
</launch>

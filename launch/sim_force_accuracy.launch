<!-- Force-sensor experiment (paper VI-B, Fig. 5, Table I), closed loop in the imperfect MuJoCo
     world: one Firefly hovers at 1.6 m on the LinearMpc (admittance off, so the estimator removes
     its own hover offset), VI state-estimate stand-in; a person pulls a nylon wire tied to a
     force sensor at its bottom (scene force_accuracy: down in z, then 45 deg off vertical in x
     and in y). The sensor is the reference: each estimate against its reading at the time the
     estimate was published. Runs unpaced in whole-command lockstep, judged from the flight
     recorders; ends by itself and writes OUT_DIR/metrics.json (rms_fx_N, rms_fy_N, rms_fz_N,
     ...), force_accuracy.csv, force_accuracy.png, world.bag and MAV.bag.
       roslaunch passive_force_control sim_force_accuracy.launch out_dir:=/tmp/fa seed:=3 -->
<launch>
  <arg name="out_dir" default="$(find passive_force_control)/out/force_accuracy"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="vi" doc="state estimate stand-in: vi (paper) or mocap"/>
  <arg name="rviz" default="false"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)" doc="lockstep pacing: results do not depend on it; 0 = as fast as lockstep allows"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/force_accuracy.yaml" doc="scene: vehicle start, wire, sensor, the person's pulls, the world's imperfections"/>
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
    <arg name="record_topics" value="/ground_truth/$(arg mav_name)/odometry:nav_msgs/Odometry
      /ground_truth/$(arg mav_name)/external_wrench:geometry_msgs/WrenchStamped
      /ground_truth/$(arg mav_name)/force_sensor:geometry_msgs/WrenchStamped
      /ground_truth/wire_tensions:std_msgs/Float64MultiArray"/>
  </include>

  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="master"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="with_admittance" value="false"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <arg name="wait_for_first_reference" value="true"/>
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

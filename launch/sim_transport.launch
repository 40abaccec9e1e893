<!-- Collaborative transport (paper VI-E) in the MuJoCo world: firefly1 (master) and firefly2
     (slave, admittance k_x = k_y = 0, k_z = 10 N/m) carry the 1.2 m / 370 g tube on nylon wires,
     with VI state-estimate stand-ins. No topic is shared between the vehicles. Ends by itself and
     writes out_dir/metrics.json, transport.csv, transport_xy.png, transport_slave.png.
       roslaunch passive_force_control sim_transport.launch out_dir:=/tmp/transport seed:=3 -->
<launch>
  <arg name="out_dir" default="/tmp/pfc_transport"/>
  <arg name="seed" default="1"/>
  <arg name="rviz" default="false"/>
  <arg name="estimator" default="vi" doc="state-estimate stand-in: vi (paper) or mocap"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/transport.yaml"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/transport.yaml"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="real_time_factor" default="$(eval 1.0 if arg('rviz') else 0.0)"
       doc="lockstep pacing: results do not depend on it; 0 = as fast as the whole-chain lockstep allows"/>
  <arg name="driver_required" default="true" doc="the launch ends when the driver is done (false inside rostest)"/>

  <!-- Model mismatch and scene overrides (world.launch; empty keeps the scene's): sweeps vary these. -->
  <arg name="mismatch" default=""/>
  <arg name="mismatch_mass" default=""/>
  <arg name="mismatch_inertia" default=""/>
  <arg name="mismatch_thrust_constant" default=""/>
  <arg name="payload_mass" default=""/>
  <arg name="wire_length" default=""/>
  <!-- One injected fault (docs/faults.md); empty = the scene's faults only. -->
  <arg name="fault" default=""/>
  <arg name="fault_start" default=""/>
  <arg name="fault_duration" default=""/>
  <arg name="fault_magnitude" default=""/>
  <arg name="fault_target" default=""/>
  <arg name="stack_restart_signal" default="INT" doc="how stack_restart stops the manager: INT (a clean stop, its nodelets unload) or KILL (a crash: the flight log is recovered from BAG.active)"/>
  <arg name="fault_recovery_window" default="4.0" doc="s after the fault's end in which it must recover"/>
  <arg name="respawn" default="$(eval fault == 'stack_restart')" doc="the vehicle managers respawn (stack_restart; a scene YAML with one needs respawn:=true)"/>
  <!-- The driver loads the world nodelet once every stack is up and connected to it. -->
  <include file="$(find passive_force_control)/launch/world.launch">
    <arg name="load" value="false"/>
    <arg name="mismatch" value="$(arg mismatch)"/>
    <arg name="mismatch_mass" value="$(arg mismatch_mass)"/>
    <arg name="mismatch_inertia" value="$(arg mismatch_inertia)"/>
    <arg name="mismatch_thrust_constant" value="$(arg mismatch_thrust_constant)"/>
    <arg name="payload_mass" value="$(arg payload_mass)"/>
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
    <arg name="record_topics" value="/ground_truth/payload/pose:geometry_msgs/PoseStamped
      /ground_truth/wire_tensions:std_msgs/Float64MultiArray
      /ground_truth/firefly1/odometry:nav_msgs/Odometry /ground_truth/firefly2/odometry:nav_msgs/Odometry
      /ground_truth/firefly1/external_wrench:geometry_msgs/WrenchStamped
      /ground_truth/firefly2/external_wrench:geometry_msgs/WrenchStamped"/>
  </include>
  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="firefly1"/>
    <arg name="record_bag" value="$(arg out_dir)/firefly1.bag"/>
    <arg name="role" value="master"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="wait_for_first_reference" value="true"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>
  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="firefly2"/>
    <arg name="record_bag" value="$(arg out_dir)/firefly2.bag"/>
    <arg name="role" value="slave"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="wait_for_first_reference" value="true"/>
    <arg name="respawn" value="$(arg respawn)"/>
  </include>

  <node pkg="passive_force_control" type="scenario_transport.py" name="transport_driver"
        output="screen" required="$(arg driver_required)">
    <param name="config" value="$(arg scenario_config)"/>
    <!-- k_z of the slave: the one admittance base file (the slave overlay does not change it). -->
    <param name="slave_admittance_config" value="$(find passive_force_control)/config/admittance.yaml"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <!-- The judge's view of the faults (docs/faults.md, outcome metrics): the scene's list and
         the launch line's one. -->
    <param name="world_config" value="$(arg world_config)"/>
    <param name="fault" type="str" value="$(arg fault)"/>
    <param name="fault_start" type="str" value="$(arg fault_start)"/>
    <param name="fault_duration" type="str" value="$(arg fault_duration)"/>
    <param name="fault_target" type="str" value="$(arg fault_target)"/>
    <param name="stack_restart_signal" type="str" value="$(arg stack_restart_signal)"/>
    <param name="fault_recovery_window" value="$(arg fault_recovery_window)"/>
  </node>
</launch>

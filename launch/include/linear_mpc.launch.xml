<!-- LinearMpc (position and attitude control) in a vehicle's nodelet manager. Topics relative to
     the vehicle namespace: odometry, reference, reference_trajectory, [external_wrench] ->
     command/attitude_thrust (one per odometry message), predicted_trajectory; /diagnostics. -->
<launch>
  <arg name="manager"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="mav_name"/>
  <arg name="vehicle_config" default="$(find passive_force_control)/config/firefly.yaml"/>
  <arg name="mpc_config" default="$(find passive_force_control)/config/linear_mpc.yaml"/>
  <arg name="disturbance_source" default="" doc="none | observer | external_wrench; empty: the YAML's"/>
  <arg name="admittance_config" default="" doc="the admittance controller's config files (space-separated): the MPC predicts its compliant reference; empty: no admittance"/>
  <arg name="wait_for_reference" default="false" doc="the command for odometry k waits for the reference stamped k"/>
  <arg name="wait_for_first_reference" default="false"/>
  <arg name="reference_timeout" default="0.5"/>
  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="linear_mpc"
        args="passive_force_control/LinearMpc $(arg manager)" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="config_files" value="$(arg mpc_config)"/>
    <param if="$(eval admittance_config != '')" name="admittance_config_files" value="$(arg admittance_config)"/>
    <param name="vehicle_config" value="$(arg vehicle_config)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="wait_for_reference" value="$(arg wait_for_reference)"/>
    <param name="wait_for_first_reference" value="$(arg wait_for_first_reference)"/>
    <param name="reference_timeout" value="$(arg reference_timeout)"/>
    <param if="$(eval disturbance_source != '')" name="disturbance_source" value="$(arg disturbance_source)"/>
  </node>
</launch>

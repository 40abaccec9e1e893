<!-- AdmittanceController (paper V) in a vehicle's nodelet manager. Topics are relative to the
     vehicle namespace: external_wrench, desired_pose, desired_trajectory, odometry -> reference,
     status. Services ~engage, ~disengage, ~recalibrate, ~reset
     (std_srvs/Trigger) under admittance_controller/. -->
<launch>
  <arg name="manager"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="mav_name"/>
  <arg name="admittance_config" default="$(find passive_force_control)/config/admittance.yaml $(find passive_force_control)/config/admittance/slave.yaml" doc="base + role overlay (space-separated)"/>
  <arg name="chain_lockstep" default="false" doc="one reference per force_estimator_status step (stamp = its stamp)"/>
  <arg name="wait_for_desired" default="false" doc="with chain_lockstep: no reference (the world waits) before the first desired pose/trajectory"/>
  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="admittance_controller"
        args="passive_force_control/AdmittanceController $(arg manager)" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="config_files" value="$(arg admittance_config)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="chain_lockstep" value="$(arg chain_lockstep)"/>
    <param name="wait_for_desired" value="$(arg wait_for_desired)"/>
  </node>
</launch>

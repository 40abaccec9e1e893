<!-- AdmittanceController (paper V) in a vehicle's nodelet manager. Topics are relative to the
     vehicle namespace: external_wrench, desired_pose, desired_trajectory, odometry -> reference,
     status, virtual_spring_marker. Services ~engage, ~disengage, ~recalibrate, ~reset
     (std_srvs/Trigger) under admittance_controller/. -->
<launch>
  <arg name="manager"/>
  <arg name="mav_name"/>
  <arg name="admittance_config" default="$(find passive_force_control)/config/admittance.yaml $(find passive_force_control)/config/admittance/slave.yaml" doc="base + role overlay (space-separated)"/>
  <node pkg="nodelet" type="nodelet" name="admittance_controller"
        args="load passive_force_control/AdmittanceController $(arg manager)" output="screen">
    <param name="config_files" value="$(arg admittance_config)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
  </node>
</launch>

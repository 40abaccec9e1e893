<!-- VehicleMarkers (rviz) in a vehicle's nodelet manager: `markers` (MarkerArray) from the
     vehicle's odometry, external_wrench, force_estimator_status, status, reference,
     predicted_trajectory and /ground_truth/<mav>/external_wrench, in-process. Subscribes to them
     only while someone listens on `markers`; costs nothing otherwise. -->
<launch>
  <arg name="manager"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="mav_name"/>
  <arg name="force_scale" default="" doc="m of arrow per N; empty: /pfc_rviz/force_scale, else 0.1"/>
  <arg name="show_covariance" default="" doc="true: ellipsoid of the force covariance at the arrow tip; empty: /pfc_rviz/show_covariance, else false"/>
  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="vehicle_markers"
        args="passive_force_control/VehicleMarkers $(arg manager)" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="mav_name" value="$(arg mav_name)"/>
    <param if="$(eval force_scale != '')" name="force_scale" type="double" value="$(arg force_scale)"/>
    <param if="$(eval show_covariance != '')" name="show_covariance" type="bool" value="$(arg show_covariance)"/>
  </node>
</launch>

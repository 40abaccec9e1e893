<!-- ForceEstimator (USQUE UKF, paper IV) in a vehicle's nodelet manager. Topics relative to the
     vehicle namespace: odometry, rotor_speeds -> external_wrench (one per fused odometry, stamp = its stamp), external_wrench_covariance,
     estimated_odometry, force_estimator_status; diagnostics on
     /diagnostics. See docs/estimation.md. -->
<launch>
  <arg name="manager"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="mav_name"/>
  <arg name="vehicle_config" default="$(find passive_force_control)/config/firefly.yaml"/>
  <arg name="estimator_config" default="$(find passive_force_control)/config/force_estimator.yaml $(find passive_force_control)/config/estimator/vi.yaml" doc="base + sensor overlay (space-separated)"/>
  <arg name="publish_debug_addresses" default="false" doc="publish ~debug/external_wrench_address (zero-copy test)"/>
  <arg name="offset_calibration" default="false" doc="the estimator removes its hover offset itself (offset_calibration, for a vehicle without the admittance FSM)"/>
  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="force_estimator"
        args="passive_force_control/ForceEstimator $(arg manager)" output="screen"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="config_files" value="$(arg estimator_config)"/>
    <param name="vehicle_config" value="$(arg vehicle_config)"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="body_frame" value="$(arg mav_name)/base_link"/>
    <param name="publish_debug_addresses" value="$(arg publish_debug_addresses)"/>
    <rosparam if="$(arg offset_calibration)" param="overrides">{offset_calibration: {enabled: true}}</rosparam>
  </node>
</launch>

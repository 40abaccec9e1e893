<!-- HardwareBridge of one vehicle, loaded into that vehicle's nodelet manager (see
     vehicle.launch; included inside the vehicle's namespace). LCM <mav>/state and
     <mav>/rotor_speeds -> odometry, rotor_speeds; command/attitude_thrust -> LCM <mav>/command. -->
<launch>
  <arg name="manager"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="mav_name"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="vehicle_config" default="$(find passive_force_control)/config/firefly.yaml"/>
  <arg name="stale_timeout" default="0.05" doc="s without a state (sim time in simulation) -> stale"/>
  <arg name="publish_clock" default="false" doc="publish /clock from the world's step time (a vehicle under its own ROS master with sim time)"/>
  <arg name="clock_topic" default="/clock"/>
  <arg name="allow_network" default="false" doc="accept an LCM URL that leaves the host (ttl >= 1: world and vehicle on different machines, docs/security.md)"/>

  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="hardware_bridge"
        args="passive_force_control/HardwareBridge $(arg manager)" output="screen" required="$(eval not respawn)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="lcm_url" value="$(arg lcm_url)"/>
    <param name="vehicle_config" value="$(arg vehicle_config)"/>
    <param name="stale_timeout" value="$(arg stale_timeout)"/>
    <param name="stale_wall_timeout" value="1.0"/>
    <param name="publish_clock" value="$(arg publish_clock)"/>
    <param name="clock_topic" value="$(arg clock_topic)"/>
    <param name="allow_network" value="$(arg allow_network)"/>
    <param name="max_tilt" value="0.6"/>
    <param name="max_yaw_rate" value="3.0"/>
  </node>
</launch>

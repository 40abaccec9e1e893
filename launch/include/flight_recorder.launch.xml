<!-- The FlightRecorder nodelet in an existing manager (docs/recorder.md). Include it inside the
     vehicle's namespace group (relative topics = that vehicle's) or next to the world's manager:
       <include file="$(find passive_force_control)/launch/include/flight_recorder.launch.xml">
         <arg name="manager" value="$(arg manager)"/>
         <arg name="bag_file" value="$(arg out_dir)/$(arg mav_name).bag"/>
         <arg name="preset" value="vehicle"/>
       </include>
     The bag is written as BAG.active and renamed to BAG when closed (~close service or unload). -->
<launch>
  <arg name="manager" doc="nodelet manager to load into (same process as the recorded publishers)"/>
  <arg name="respawn" default="false" doc="the loader respawns (vehicle.launch respawn:=true: the manager may be restarted)"/>
  <arg name="respawn_delay" default="0"/>
  <arg name="bag_file" doc="path of the bag (.bag); missing folders are created"/>
  <arg name="preset" default="vehicle" doc="vehicle | world: config/flight_recorder_PRESET.yaml"/>
  <arg name="config_files" default="$(find passive_force_control)/config/flight_recorder.yaml $(find passive_force_control)/config/flight_recorder_$(arg preset).yaml"
       doc="base + overlays; replaces the preset"/>
  <arg name="topics" default="" doc="replaces the preset's list: 'TOPIC:PKG/MSG TOPIC:PKG/MSG ...'"/>
  <arg name="name" default="flight_recorder"/>
  <arg name="required" default="false"/>

  <node pkg="passive_force_control" type="pfc_nodelet_loader" name="$(arg name)" args="passive_force_control/FlightRecorder $(arg manager)"
        output="screen" required="$(arg required)"
        respawn="$(arg respawn)" respawn_delay="$(arg respawn_delay)">
    <param name="config_files" value="$(arg config_files)"/>
    <param name="bag_file" value="$(arg bag_file)"/>
    <param if="$(eval topics != '')" name="topics" value="$(arg topics)"/>
  </node>
</launch>

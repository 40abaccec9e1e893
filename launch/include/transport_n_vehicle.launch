<!-- One vehicle's master in the N-vehicle transport (scripts/run_transport_n.py starts one per
     vehicle): the vehicle's stack (vehicle.launch, the same configuration per role as in every
     scenario) on sim time from its own HardwareBridge (~publish_clock), its flight recorder and
     its scenario participant. On a real onboard computer the same stack comes from
     onboard.launch and the participant is the vehicle's mission (docs/multi_master.md). -->
<launch>
  <arg name="mav_name"/>
  <arg name="role" doc="master or slave"/>
  <arg name="out_dir"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/transport_n.yaml"/>
  <arg name="estimator" default="vi"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>

  <!-- No world on this master: the bridge's /clock is the world's step time. -->
  <param name="/use_sim_time" value="true"/>
  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="$(arg role)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="publish_clock" value="true"/>
    <arg name="wait_for_first_reference" value="true"/>
    <arg name="record_bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
  </include>
  <node pkg="passive_force_control" type="scenario_transport_n.py" name="transport_n_participant"
        ns="$(arg mav_name)" output="screen" required="true">
    <param name="mode" value="participant"/>
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="config" value="$(arg scenario_config)"/>
    <param name="bag" value="$(arg out_dir)/$(arg mav_name).bag"/>
    <param name="ready_file" value="$(arg out_dir)/$(arg mav_name).ready"/>
    <param name="log_closed_file" value="$(arg out_dir)/$(arg mav_name).log_closed"/>
  </node>
</launch>

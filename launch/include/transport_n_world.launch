<!-- The world's master in the N-vehicle transport (scripts/run_transport_n.py starts it): the
     MuJoCo world (loaded by the judge) with its flight recorder, and the world-side judge. No
     vehicle stack runs on this master: the vehicles reach the world over LCM only. -->
<launch>
  <arg name="out_dir"/>
  <arg name="vehicles" doc="N"/>
  <arg name="world_config" doc="the generated scene's YAML (the launcher writes it into out_dir)"/>
  <arg name="scenario_config" default="$(find passive_force_control)/config/scenarios/transport_n.yaml"/>
  <arg name="seed" default="1"/>
  <arg name="estimator" default="vi"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="record_topics" doc="the world's flight log: payload, wire tensions, every vehicle's ground truth"/>
  <arg name="go_file" default="" doc="the judge loads the world once this file exists (the launcher's go)"/>
  <arg name="mismatch" default=""/>
  <arg name="real_time_factor" default="0.0"/>

  <include file="$(find passive_force_control)/launch/world.launch">
    <arg name="load" value="false"/>
    <arg name="world_config" value="$(arg world_config)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="mismatch" value="$(arg mismatch)"/>
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="record_bag" value="$(arg out_dir)/world.bag"/>
    <arg name="record_topics" value="$(arg record_topics)"/>
  </include>

  <node pkg="passive_force_control" type="scenario_transport_n.py" name="transport_n_judge"
        output="screen" required="true">
    <param name="mode" value="judge"/>
    <param name="config" value="$(arg scenario_config)"/>
    <param name="vehicles" value="$(arg vehicles)"/>
    <param name="out_dir" value="$(arg out_dir)"/>
    <param name="go_file" value="$(arg go_file)"/>
    <!-- k_z of every slave: the one admittance base file (the slave overlay does not change it). -->
    <param name="slave_admittance_config" value="$(find passive_force_control)/config/admittance.yaml"/>
  </node>
</launch>

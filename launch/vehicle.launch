<!-- One vehicle's stack in one nodelet manager: HardwareBridge (LCM link to the MuJoCo world or
     a real driver), ForceEstimator, AdmittanceController, LinearMpc. Zero-copy between them.
     roslaunch passive_force_control vehicle.launch mav_name:=firefly1 role:=slave estimator:=vi
     One configuration per vehicle: the args choose the admittance role and the state-estimate
     sensor; the files are the same base + overlays in every scenario (docs/parameters.md). -->
<launch>
  <arg name="mav_name" default="firefly1"/>
  <arg name="role" default="slave" doc="admittance role overlay: master (axes off, tracks its trajectory), slave or leash"/>
  <arg name="estimator" default="vi" doc="state-estimate sensor overlay of the ForceEstimator: vi or mocap"/>
  <arg name="vehicle_config" default="$(find passive_force_control)/config/firefly.yaml"/>
  <arg name="with_bridge" default="true" doc="false on a real vehicle whose driver publishes odometry/rotor_speeds"/>
  <arg name="with_estimator" default="true"/>
  <arg name="with_admittance" default="true"/>
  <arg name="with_mpc" default="true"/>
  <arg name="markers" default="true" doc="VehicleMarkers nodelet: rviz markers on `markers` (idle without a listener)"/>
  <arg name="config_dir" default="$(find passive_force_control)/config"/>
  <arg name="admittance_config" value="$(arg config_dir)/admittance.yaml $(arg config_dir)/admittance/$(arg role).yaml"/>
  <arg name="estimator_tuning" default="" doc="an extra ForceEstimator overlay after the sensor's, config/estimator/NAME.yaml (sim_wall_collision: mocap_impact); empty or none (every other scenario): no extra overlay"/>
  <arg name="estimator_tuning_config" value="$(eval '' if arg('estimator_tuning') in ('', 'none') else arg('config_dir') + '/estimator/' + arg('estimator_tuning') + '.yaml')"/>
  <arg name="estimator_config" value="$(arg config_dir)/force_estimator.yaml $(arg config_dir)/estimator/$(arg estimator).yaml $(arg estimator_tuning_config)"/>
  <arg name="mpc_config" value="$(arg config_dir)/linear_mpc.yaml"/>
  <arg name="mpc_disturbance_source" default="" doc="expert comparison knob (sim_hover): none | observer | external_wrench; empty (every scenario): the YAML's"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="allow_network" default="false" doc="the bridge accepts an LCM URL that leaves the host (docs/security.md, docs/multi_master.md)"/>
  <arg name="publish_clock" default="false" doc="the bridge publishes /clock from the world's step time: a vehicle under its own ROS master on sim time (docs/multi_master.md)"/>
  <arg name="chain_lockstep" default="$(arg with_bridge)" doc="the command for odometry k comes from step k's estimator -> admittance -> MPC chain (docs/bridge.md Protocol); needs estimator and admittance"/>
  <arg name="wait_for_first_reference" default="false" doc="no command before the scenario's first input (the world waits at step 0): with the chain the admittance waits for its first desired pose/trajectory, without it the MPC for its first reference"/>
  <arg name="reference_timeout" default="1.5" doc="wall s a step waits for its reference before the counted fallback (below the world's 2 s lockstep timeout; a stall shorter than this does not change the flight)"/>
  <arg name="chain" value="$(eval chain_lockstep and with_estimator and with_admittance)"/>
  <arg name="manager" default="$(arg mav_name)_manager"/>
  <arg name="num_worker_threads" default="2" doc="the manager's worker threads (docs/performance.md)"/>
  <arg name="chain_queue" default="" doc="non-empty: the estimator, admittance and MPC serve their inputs and timers on one shared callback queue and thread of this name instead of the manager's worker threads (docs/performance.md); empty: the manager's"/>
  <arg name="record_bag" default="" doc="path of the vehicle's flight log (FlightRecorder, vehicle preset); empty = off"/>
  <arg name="respawn" default="false" doc="false: the manager is required (its death ends the launch); true: the manager and the nodelet loaders respawn (stack_restart, docs/faults.md)"/>
  <arg name="respawn_delay" default="1.0" doc="s before the recorder's loader is restarted (respawn:=true), so it does not race the respawning manager; the other loaders wait 2 s more, so the new flight log is open before the new stack answers its first state"/>
  <arg name="stack_respawn_delay" value="$(eval float(arg('respawn_delay')) + 2.0)"/>
  <!-- Driver-side topics (relative to the vehicle namespace); onboard.launch remaps them. -->
  <arg name="odometry_topic" default="odometry"/>
  <arg name="rotor_speeds_topic" default="rotor_speeds"/>
  <arg name="command_topic" default="command/attitude_thrust"/>

  <group ns="$(arg mav_name)">
    <param name="mav_name" value="$(arg mav_name)"/>
    <param name="chain_callback_queue" value="$(arg chain_queue)"/>
    <remap from="odometry" to="$(arg odometry_topic)"/>
    <remap from="rotor_speeds" to="$(arg rotor_speeds_topic)"/>
    <remap from="command/attitude_thrust" to="$(arg command_topic)"/>
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"
          required="$(eval not respawn)" respawn="$(arg respawn)">
      <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
    </node>
    <!-- The nodelet loaders below (pfc_nodelet_loader: `nodelet load` that also exits when the
         manager is gone, so respawn:=true reloads it; docs/faults.md) only load their nodelet
         and watch the manager (no bond, wall-clock checks): without /clock they
         are not woken at every lockstep step (the nodelets run on the manager's clock; none of
         them uses /clock itself). Not with publish_clock: a
         loader's remaps apply to its nodelet, and the bridge then publishes /clock itself. -->
    <remap unless="$(arg publish_clock)" from="/clock" to="/clock_unused_by_nodelet_loaders"/>
    <include if="$(eval record_bag != '')" file="$(find passive_force_control)/launch/include/flight_recorder.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg respawn_delay)"/>
      <arg name="bag_file" value="$(arg record_bag)"/>
      <arg name="preset" value="vehicle"/>
    </include>
    <include if="$(arg with_bridge)" file="$(find passive_force_control)/launch/include/hardware_bridge.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg stack_respawn_delay)"/>
      <arg name="mav_name" value="$(arg mav_name)"/>
      <arg name="lcm_url" value="$(arg lcm_url)"/>
      <arg name="publish_clock" value="$(arg publish_clock)"/>
      <arg name="allow_network" value="$(arg allow_network)"/>
    </include>
    <include if="$(arg with_estimator)" file="$(find passive_force_control)/launch/include/force_estimator.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg stack_respawn_delay)"/>
      <arg name="mav_name" value="$(arg mav_name)"/>
      <arg name="vehicle_config" value="$(arg vehicle_config)"/>
      <arg name="estimator_config" value="$(arg estimator_config)"/>
      <!-- One offset removal in the chain: the admittance FSM's, or without it the estimator's. -->
      <arg name="offset_calibration" value="$(eval not with_admittance)"/>
    </include>
    <include if="$(arg with_admittance)" file="$(find passive_force_control)/launch/include/admittance.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg stack_respawn_delay)"/>
      <arg name="mav_name" value="$(arg mav_name)"/>
      <arg name="admittance_config" value="$(arg admittance_config)"/>
      <arg name="chain_lockstep" value="$(arg chain)"/>
      <arg name="wait_for_desired" value="$(eval chain and wait_for_first_reference)"/>
    </include>
    <include if="$(arg with_mpc)" file="$(find passive_force_control)/launch/include/linear_mpc.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg stack_respawn_delay)"/>
      <arg name="mav_name" value="$(arg mav_name)"/>
      <arg name="vehicle_config" value="$(arg vehicle_config)"/>
      <arg name="mpc_config" value="$(arg mpc_config)"/>
      <arg name="admittance_config" value="$(eval arg('admittance_config') if arg('with_admittance') else '')"/>
      <arg name="disturbance_source" value="$(arg mpc_disturbance_source)"/>
      <arg name="wait_for_reference" value="$(arg chain)"/>
      <arg name="wait_for_first_reference" value="$(eval wait_for_first_reference and not chain)"/>
      <arg name="reference_timeout" value="$(arg reference_timeout)"/>
    </include>
    <include if="$(arg markers)" file="$(find passive_force_control)/launch/include/vehicle_markers.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="respawn" value="$(arg respawn)"/>
      <arg name="respawn_delay" value="$(arg stack_respawn_delay)"/>
      <arg name="mav_name" value="$(arg mav_name)"/>
    </include>
  </group>
</launch>

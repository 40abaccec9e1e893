<!-- Benchmark of the onboard stack as it runs on the vehicle (docs/performance.md): onboard.launch
     (ForceEstimator + AdmittanceController + LinearMpc in one manager, wall time, no /clock, no
     bridge), fed at 100 Hz by a replay of the slave's recorded odometry, rotor speeds and desired
     poses, with the ChainProbe nodelet in the same manager as the only command subscriber (the
     driver's part). The probe writes the CPU share and the chain latency to `output`.
       roslaunch passive_force_control bench_onboard.launch output:=/tmp/onboard_stack.json -->
<launch>
  <arg name="mav_name" default="firefly2"/>
  <arg name="bag" default="$(find passive_force_control)/benchmarks/data/transport_slave_inputs.bag"/>
  <arg name="source_ns" default="/firefly2" doc="the vehicle's namespace in the bag"/>
  <arg name="bag_start" default="0.0" doc="s into the bag"/>
  <arg name="output"/>
  <arg name="warmup" default="5.0"/>
  <arg name="duration" default="25.0"/>
  <arg name="num_worker_threads" default="2"/>
  <arg name="chain_queue" default="" doc="vehicle.launch chain_queue (docs/performance.md)"/>

  <include file="$(find passive_force_control)/launch/onboard.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="slave"/>
    <arg name="num_worker_threads" value="$(arg num_worker_threads)"/>
    <arg name="chain_queue" value="$(arg chain_queue)"/>
  </include>
  <group ns="$(arg mav_name)">
    <node pkg="nodelet" type="nodelet" name="chain_probe"
          args="load passive_force_control/ChainProbe $(arg mav_name)_manager" output="screen">
      <param name="output" value="$(arg output)"/>
      <param name="warmup" value="$(arg warmup)"/>
      <param name="duration" value="$(arg duration)"/>
    </node>
    <node pkg="passive_force_control" type="pfc_replay_vehicle_inputs.py" name="vehicle_input_replay"
          output="screen" args="--bag $(arg bag) --source-ns $(arg source_ns) --start $(arg bag_start)">
      <param name="connect_wait" value="3.0"/>
    </node>
  </group>
</launch>

<!-- The MuJoCo world that plays the vehicles' hardware, in its own nodelet manager. It publishes
     /clock (so everything runs on sim time), ground truth, tf and markers, and talks to each
     vehicle's HardwareBridge over LCM.
       roslaunch passive_force_control world.launch scene:=transport estimator:=vi
     Lockstep (default): the world steps only when every vehicle answered the step, so a seed
     reproduces a run bit for bit whatever the machine load. lockstep:=false paces in real time.
     load:=false sets the world's parameters and starts its manager only: a scenario driver loads
     the MujocoWorld nodelet (name mujoco_world) once every observer is up (pfc_scenario.stack). -->
<launch>
  <arg name="scene" default="hover_wire" doc="scene name: config/scenes/SCENE.yaml"/>
  <arg name="world_config" default="$(find passive_force_control)/config/scenes/$(arg scene).yaml"/>
  <arg name="nodelet_config" default="$(find passive_force_control)/config/world.yaml"/>
  <arg name="seed" default="-1" doc="noise seed; -1 keeps the world_config's"/>
  <arg name="estimator" default="" doc="mocap or vi; empty keeps the world_config's"/>
  <arg name="mismatch" default="" doc="one fraction f: truth mass, inertia *(1+f), thrust constant *(1-f); empty keeps the scene's"/>
  <arg name="mismatch_mass" default="" doc="fraction in (-0.5, 0.5): true mass = nominal*(1+f); empty keeps the scene's (or mismatch's)"/>
  <arg name="mismatch_inertia" default="" doc="fraction in (-0.5, 0.5): true inertia = nominal*(1+f)"/>
  <arg name="mismatch_thrust_constant" default="" doc="fraction in (-0.5, 0.5): true thrust constant = nominal*(1+f)"/>
  <arg name="payload_mass" default="" doc="kg, the scene's payload body (refused without one); empty keeps the scene's"/>
  <arg name="wire_length" default="" doc="m, every wire the scene lists (refused without one); empty keeps the scene's"/>
  <arg name="fault" default="" doc="one injected fault (docs/faults.md): gust, rotor_efficiency, rotor_failure, odometry_dropout, odometry_jump, wire_break, lcm_loss, lcm_delay, wind, wire_snag, stack_restart, world_restart; empty = the scene's faults only"/>
  <arg name="fault_start" default="" doc="s of sim time; empty = 0"/>
  <arg name="fault_duration" default="" doc="s; empty or 0 = permanent"/>
  <arg name="fault_magnitude" default="" doc="N (gust), fraction (rotor_efficiency, lcm_loss), m (odometry_jump), s (lcm_delay), m/s (wind, along +x from the launch line)"/>
  <arg name="fault_target" default="" doc="vehicle (or wire for wire_break, wire_snag); empty = the first"/>
  <arg name="checkpoint_file" default="" doc="world_restart: the world's checkpoint at the fault (the sim launches: OUT/world.checkpoint)"/>
  <arg name="lockstep" default="true"/>
  <arg name="real_time_factor" default="0" doc="pacing target; 0 = as fast as lockstep allows (needs > 0 without lockstep)"/>
  <arg name="end_time" default="0" doc="s of sim time after which the world stops; 0 = never"/>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="allow_network" default="false" doc="accept an LCM URL that leaves the host (vehicles on other machines, docs/multi_master.md)"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find passive_force_control)/rviz/pfc.rviz"/>
  <arg name="manager" default="world_manager"/>
  <arg name="record_bag" default="" doc="path of the world's bag (FlightRecorder in the world's manager, world preset); empty = off"/>
  <arg name="record_topics" default="" doc="'TOPIC:PKG/MSG ...' replacing the world preset's list (add the vehicles' ground truth)"/>
  <arg name="load" default="true" doc="false: a scenario driver loads the world nodelet later"/>

  <param name="/use_sim_time" value="true"/>

  <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen" required="true">
    <param name="num_worker_threads" value="2"/>
  </node>
  <!-- The nodelet's private parameters, whoever loads it. -->
  <group ns="mujoco_world">
    <param name="world_config" value="$(arg world_config)"/>
    <param name="config_file" value="$(arg nodelet_config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="estimator" value="$(arg estimator)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="end_time" value="$(arg end_time)"/>
    <param name="lcm_url" value="$(arg lcm_url)"/>
    <param name="checkpoint_file" value="$(arg checkpoint_file)"/>
    <param name="allow_network" value="$(arg allow_network)"/>
    <param if="$(eval mismatch != '')" name="mismatch" type="double" value="$(arg mismatch)"/>
    <param if="$(eval mismatch_mass != '')" name="mismatch_mass" type="double" value="$(arg mismatch_mass)"/>
    <param if="$(eval mismatch_inertia != '')" name="mismatch_inertia" type="double" value="$(arg mismatch_inertia)"/>
    <param if="$(eval mismatch_thrust_constant != '')" name="mismatch_thrust_constant" type="double" value="$(arg mismatch_thrust_constant)"/>
    <param if="$(eval payload_mass != '')" name="payload_mass" type="double" value="$(arg payload_mass)"/>
    <param if="$(eval wire_length != '')" name="wire_length" type="double" value="$(arg wire_length)"/>
    <param if="$(eval fault != '')" name="fault" type="str" value="$(arg fault)"/>
    <param if="$(eval fault_start != '')" name="fault_start" type="double" value="$(arg fault_start)"/>
    <param if="$(eval fault_duration != '')" name="fault_duration" type="double" value="$(arg fault_duration)"/>
    <param if="$(eval fault_magnitude != '')" name="fault_magnitude" type="double" value="$(arg fault_magnitude)"/>
    <param if="$(eval fault_target != '')" name="fault_target" type="str" value="$(arg fault_target)"/>
  </group>
  <node if="$(arg load)" pkg="nodelet" type="nodelet" name="mujoco_world"
        args="load passive_force_control/MujocoWorld $(arg manager)" output="screen" required="true"/>

  <!-- The recorder's loader keeps only a bond (steady clock): not woken by /clock at every step. -->
  <group>
    <remap from="/clock" to="/clock_unused_by_nodelet_loaders"/>
    <include if="$(eval record_bag != '')" file="$(find passive_force_control)/launch/include/flight_recorder.launch.xml">
      <arg name="manager" value="$(arg manager)"/>
      <arg name="bag_file" value="$(arg record_bag)"/>
      <arg name="preset" value="world"/>
      <arg name="topics" value="$(arg record_topics)"/>
    </include>
  </group>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(arg rviz_config)"/>
</launch>

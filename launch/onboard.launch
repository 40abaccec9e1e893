<!-- One vehicle's flight stack on the real onboard computer: the same nodelets as in simulation,
     without the LCM HardwareBridge. The vehicle's own drivers provide odometry (state estimator:
     motion capture or visual-inertial) and measured rotor speeds, and take the attitude-thrust
     command; remap their topics here.
     roslaunch passive_force_control onboard.launch mav_name:=firefly2 role:=slave \
       odometry_topic:=/firefly2/msf_core/odometry rotor_speeds_topic:=/firefly2/rotor_speeds -->
<launch>
  <arg name="mav_name" default="firefly1"/>
  <arg name="role" default="slave" doc="master, slave or leash (config/admittance/ROLE.yaml)"/>
  <arg name="odometry_topic" default="odometry" doc="nav_msgs/Odometry of the state estimator (twist in the body frame)"/>
  <arg name="rotor_speeds_topic" default="rotor_speeds" doc="passive_force_control/RotorSpeeds from the autopilot driver"/>
  <arg name="command_topic" default="command/attitude_thrust" doc="passive_force_control/AttitudeThrust to the autopilot driver"/>
  <arg name="vehicle_config" default="$(find passive_force_control)/config/firefly.yaml"/>
  <arg name="num_worker_threads" default="2" doc="the manager's worker threads (docs/performance.md)"/>
  <arg name="chain_queue" default="" doc="vehicle.launch chain_queue (docs/performance.md)"/>
  <arg name="estimator" default="vi" doc="the vehicle's state-estimate sensor: vi or mocap (ForceEstimator overlay)"/>

  <param name="use_sim_time" value="false"/>
  <include file="$(find passive_force_control)/launch/vehicle.launch">
    <arg name="mav_name" value="$(arg mav_name)"/>
    <arg name="role" value="$(arg role)"/>
    <arg name="with_bridge" value="false"/>
    <arg name="odometry_topic" value="$(arg odometry_topic)"/>
    <arg name="rotor_speeds_topic" value="$(arg rotor_speeds_topic)"/>
    <arg name="command_topic" value="$(arg command_topic)"/>
    <arg name="vehicle_config" value="$(arg vehicle_config)"/>
    <arg name="estimator" value="$(arg estimator)"/>
    <arg name="num_worker_threads" value="$(arg num_worker_threads)"/>
    <arg name="chain_queue" value="$(arg chain_queue)"/>
  </include>
</launch>

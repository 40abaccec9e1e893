<library path="lib/libpfc_force_estimator_nodelet">
  <class name="passive_force_control/ForceEstimator"
         type="passive_force_control::ForceEstimatorNodelet" base_class_type="nodelet::Nodelet">
    <description>USQUE UKF estimate of the external force (world) and yaw torque on the vehicle.</description>
  </class>
</library>
<library path="lib/libpfc_world_nodelet">
  <class name="passive_force_control/MujocoWorld"
         type="passive_force_control::MujocoWorldNodelet" base_class_type="nodelet::Nodelet">
    <description>MuJoCo world playing the vehicles' hardware over LCM; publishes /clock and ground truth.</description>
  </class>
</library>
<library path="lib/libpfc_hardware_bridge_nodelet">
  <class name="passive_force_control/HardwareBridge"
         type="passive_force_control::HardwareBridgeNodelet" base_class_type="nodelet::Nodelet">
    <description>LCM hardware link of one vehicle to ROS: odometry, rotor speeds, attitude-thrust commands.</description>
  </class>
</library>
<library path="lib/libpfc_linear_mpc_nodelet">
  <class name="passive_force_control/LinearMpc"
         type="passive_force_control::LinearMpcNodelet" base_class_type="nodelet::Nodelet">
    <description>Linear MPC position and attitude controller for the Firefly.</description>
  </class>
</library>
<library path="lib/libpfc_admittance_nodelet">
  <class name="passive_force_control/AdmittanceController"
         type="passive_force_control::AdmittanceControllerNodelet" base_class_type="nodelet::Nodelet">
    <description>Admittance controller with its safety finite state machine.</description>
  </class>
</library>
<library path="lib/libpfc_flight_recorder_nodelet">
  <class name="passive_force_control/FlightRecorder"
         type="passive_force_control::FlightRecorderNodelet" base_class_type="nodelet::Nodelet">
    <description>Flight recorder: the manager's topics in-process (zero-copy) into a rosbag on its own writer thread.</description>
  </class>
</library>
<library path="lib/libpfc_probe_nodelet">
  <class name="passive_force_control/ChainProbe"
         type="passive_force_control::ChainProbeNodelet" base_class_type="nodelet::Nodelet">
    <description>Benchmark stand-in for the autopilot driver: CPU share and odometry-to-command latency in the manager.</description>
  </class>
</library>
<library path="lib/libpfc_vehicle_markers_nodelet">
  <class name="passive_force_control/VehicleMarkers"
         type="passive_force_control::VehicleMarkersNodelet" base_class_type="nodelet::Nodelet">
    <description>rviz MarkerArray of one vehicle: estimated and true force arrows, yaw torque, FSM state, admittance reference, MPC prediction.</description>
  </class>
</library>

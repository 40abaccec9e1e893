# FlightRecorder preset for one vehicle's manager (relative names: the vehicle namespace).
# Every estimate, reference and command of the stack: the onboard flight log.
flight_recorder:
  topics:
    - {topic: odometry, type: nav_msgs/Odometry}
    - {topic: odometry_receipt, type: sensor_msgs/TimeReference}
    - {topic: rotor_speeds, type: passive_force_control/RotorSpeeds}
    - {topic: external_wrench, type: geometry_msgs/WrenchStamped}
    - {topic: external_wrench_covariance, type: passive_force_control/WrenchCovarianceStamped}
    - {topic: estimated_odometry, type: nav_msgs/Odometry}
    - {topic: force_estimator_status, type: passive_force_control/ForceEstimatorStatus}
    - {topic: desired_pose, type: geometry_msgs/PoseStamped}
    - {topic: desired_trajectory, type: trajectory_msgs/MultiDOFJointTrajectory}
    - {topic: reference, type: geometry_msgs/PoseStamped}
    - {topic: status, type: passive_force_control/AdmittanceStatus}
    - {topic: command/attitude_thrust, type: passive_force_control/AttitudeThrust}

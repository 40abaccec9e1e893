<?xml version="1.0"?>
<package format="3">
  <name>passive_force_control</name>
  <version>0.1.0</version>
  <description>
    Collaborative transportation with AscTec Firefly hexacopters via passive force control:
    USQUE UKF external wrench estimator, admittance controller with safety FSM, linear MPC, and a
    MuJoCo world that plays the vehicle hardware over LCM.
  </description>
  <maintainer email="dev@passive-force-control.local">passive_force_control maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <build_depend>eigen</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <build_depend>mujoco</build_depend>
  <build_depend>lcm</build_depend>
  <build_export_depend>eigen</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_eigen</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>rosbag_storage</depend>

  <test_depend>rostest</test_depend>
  <test_depend>gtest</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>

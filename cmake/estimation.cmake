# USQUE UKF external force and torque estimator (issue 3): core library, nodelet, tests, bench.

add_library(pfc_estimation
  src/estimation/force_estimator_parameters.cpp
  src/estimation/input_checker.cpp
  src/estimation/estimator_status.cpp
  src/estimation/odometry_measurement.cpp
  src/estimation/usque_force_estimator.cpp)
target_include_directories(pfc_estimation PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(pfc_estimation PUBLIC pfc_model)

install(TARGETS pfc_estimation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

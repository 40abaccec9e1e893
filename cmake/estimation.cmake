# USQUE UKF external force and torque estimator: core library, nodelet, tests, bench.

add_library(pfc_estimation
  src/estimation/estimator_monitor.cpp
  src/estimation/estimator_status.cpp
  src/estimation/force_estimator_parameters.cpp
  src/estimation/hover_offset_calibration.cpp
  src/estimation/input_checker.cpp
  src/estimation/odometry_measurement.cpp
  src/estimation/usque_force_estimator.cpp)
# Include paths (include/, Eigen) come with pfc_model.
target_link_libraries(pfc_estimation PUBLIC pfc_model)

install(TARGETS pfc_estimation
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Synthetic flights (model library + test-side controller) shared by the gtests and rostests.
  add_library(pfc_test_synthetic_flight STATIC
    test/estimation/flight_evaluation.cpp
    test/estimation/synthetic_flight.cpp)
  target_link_libraries(pfc_test_synthetic_flight PUBLIC pfc_estimation)
  target_include_directories(pfc_test_synthetic_flight PUBLIC test/estimation)
endif()

pfc_add_gtest(test_estimator_flights
  SOURCES test/estimation/test_estimator_flights.cpp
  LIBRARIES pfc_test_synthetic_flight)

pfc_add_gtest(test_estimator_inputs
  SOURCES test/estimation/test_estimator_inputs.cpp
  LIBRARIES pfc_test_synthetic_flight)

pfc_add_gtest(test_estimator_monitor
  SOURCES test/estimation/test_estimator_monitor.cpp
          test/estimation/test_hover_offset_calibration.cpp
  LIBRARIES pfc_test_synthetic_flight)

# Own binary: it replaces the global operator new to count allocations.
pfc_add_gtest(test_estimator_no_allocation
  SOURCES test/estimation/test_estimator_no_allocation.cpp test/support/allocation_counter.cpp
  LIBRARIES pfc_test_synthetic_flight)

pfc_add_benchmark(bench_estimator SOURCES benchmarks/bench_estimator.cpp LIBRARIES pfc_estimation)

# ForceEstimator nodelet (thin wrapper; target name fixed by nodelets.xml).
# Its per-message work without roscpp (conversion + core step + output message), static so
# that the nodelet carries it and test_nodelet_steps_no_allocation links it.
add_library(pfc_force_estimator_step STATIC src/nodelets/force_estimator_step.cpp)
set_target_properties(pfc_force_estimator_step PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pfc_force_estimator_step pfc_estimation pfc_nodelet_support
  ${catkin_LIBRARIES})
add_dependencies(pfc_force_estimator_step ${PROJECT_NAME}_generate_messages_cpp)
add_library(pfc_force_estimator_nodelet src/nodelets/force_estimator_nodelet.cpp
  src/nodelets/force_estimator_status_message.cpp)
target_link_libraries(pfc_force_estimator_nodelet pfc_force_estimator_step pfc_estimation
  pfc_nodelet_support ${catkin_LIBRARIES})
add_dependencies(pfc_force_estimator_nodelet ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS pfc_force_estimator_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

pfc_add_rostest_gtest(test_force_estimator_rostest test/force_estimator.test
  SOURCES test/estimation/force_estimator_rostest_node.cpp
  LIBRARIES pfc_test_synthetic_flight)
# It compares the nodelet with the core library fed the same messages. Beside other tests at
# load 20+ it differed in the 4th digit at one stamp (seen twice; the cause, probably the order
# in which the nodelet's inputs arrive, is not pinned down); alone it passes. So it runs alone.
if(TARGET test_force_estimator_rostest)
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_force_estimator.test
    PROPERTIES RUN_SERIAL TRUE)
endif()

pfc_add_rostest_gtest(test_force_estimator_zero_copy test/force_estimator_zero_copy.test
  SOURCES test/estimation/force_estimator_zero_copy_node.cpp
  LIBRARIES pfc_test_synthetic_flight)

pfc_add_rostest_gtest(test_force_estimator_bad_config test/force_estimator_bad_config.test
  SOURCES test/estimation/force_estimator_bad_config_node.cpp)

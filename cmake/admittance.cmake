# Admittance controller with its finite state machine and collision safety (paper V):
# the core library (no ROS), the nodelet, unit tests, rostests and the benchmark.

add_library(pfc_admittance
  src/admittance/admittance_axis.cpp
  src/admittance/admittance_controller.cpp
  src/admittance/admittance_desired_trajectory.cpp
  src/admittance/admittance_fsm.cpp
  src/admittance/admittance_parameters.cpp
  src/admittance/admittance_runner.cpp)
target_include_directories(pfc_admittance PUBLIC include)
target_link_libraries(pfc_admittance PUBLIC pfc_model)

pfc_add_gtest(test_admittance
  SOURCES test/admittance/test_admittance_axis.cpp test/admittance/test_admittance_fsm.cpp
          test/admittance/test_admittance_parameters.cpp
          test/admittance/test_admittance_desired_trajectory.cpp
          test/admittance/test_admittance_runner.cpp test/admittance/test_admittance_resume.cpp
  LIBRARIES pfc_admittance)

pfc_add_benchmark(bench_admittance SOURCES benchmarks/bench_admittance.cpp
  LIBRARIES pfc_admittance)

install(TARGETS pfc_admittance
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# --- nodelet ------------------------------------------------------------------------------------
# Its per-message work on the chain without roscpp (static: carried by the nodelet, linked by
# test_nodelet_steps_no_allocation).
add_library(pfc_admittance_step STATIC src/nodelets/admittance_step.cpp)
set_target_properties(pfc_admittance_step PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pfc_admittance_step pfc_admittance pfc_model ${catkin_LIBRARIES})
add_library(pfc_admittance_nodelet src/nodelets/admittance_controller_nodelet.cpp
  src/nodelets/admittance_status_message.cpp)
target_link_libraries(pfc_admittance_nodelet pfc_admittance_step pfc_admittance
  pfc_nodelet_support ${catkin_LIBRARIES})
add_dependencies(pfc_admittance_nodelet ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS pfc_admittance_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# --- rostests: a real nodelet manager -----------------------------------------------------------
pfc_add_rostest_gtest(test_admittance_nodelet test/admittance_nodelet.test
  SOURCES test/admittance/test_admittance_nodelet.cpp LIBRARIES pfc_admittance)
# Like force_estimator.test it compares the nodelet with the core library fed the same messages;
# beside a full test run at load 20+ it differed by 6.6e-5 (tolerance 1e-12) once, and passed
# alone. The cause (probably the order in which its inputs arrive) is not pinned down: it runs
# alone.
if(TARGET test_admittance_nodelet)
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_admittance_nodelet.test
    PROPERTIES RUN_SERIAL TRUE)
endif()
pfc_add_rostest_gtest(test_admittance_bad_config test/admittance_bad_config.test
  SOURCES test/admittance/test_admittance_bad_config.cpp)
if(CATKIN_ENABLE_TESTING)
  add_dependencies(test_admittance_nodelet pfc_admittance_nodelet)
  add_dependencies(test_admittance_bad_config pfc_admittance_nodelet)
endif()

# The closed loop (drone on a leash, sim_leash) is a scenario: cmake/scenarios.cmake.

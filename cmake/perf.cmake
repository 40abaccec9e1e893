# Onboard-stack benchmark (docs/performance.md): the ChainProbe nodelet (measures CPU
# and odometry -> command latency inside a vehicle's manager), the bag replay tool, their tests,
# and the estimator's regression against the recorded reference.

add_library(pfc_probe_nodelet src/nodelets/probe_chain_latency_nodelet.cpp)
target_link_libraries(pfc_probe_nodelet ${catkin_LIBRARIES})
add_dependencies(pfc_probe_nodelet ${PROJECT_NAME}_generate_messages_cpp)
install(TARGETS pfc_probe_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

catkin_install_python(PROGRAMS src/tools/pfc_replay_vehicle_inputs.py src/tools/pfc_bag_to_estimator_csv.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The replay tool refuses bags without the needed topics (no ROS master needed).
  add_test(NAME test_replay_refuses_bad_bags
    COMMAND ${CATKIN_DEVEL_PREFIX}/env.sh /usr/bin/python3
            ${PROJECT_SOURCE_DIR}/test/perf/test_replay_refuses_bad_bags.py
            ${PROJECT_SOURCE_DIR}/src/tools/pfc_replay_vehicle_inputs.py)
endif()

# USQUE step against the reference recorded from the implementation before the speed-up.
if(TARGET pfc_estimation)
  pfc_add_gtest(test_usque_regression
    SOURCES test/estimation/test_usque_regression.cpp
    LIBRARIES pfc_estimation)
endif()

# The chain nodelets' per-message work (conversion + core step + output message) allocates
# nothing once warm.
if(TARGET pfc_force_estimator_step AND TARGET pfc_admittance_step AND TARGET pfc_linear_mpc_step)
  pfc_add_gtest(test_nodelet_steps_no_allocation
    SOURCES test/perf/test_nodelet_steps_no_allocation.cpp test/support/allocation_counter.cpp
    LIBRARIES pfc_force_estimator_step pfc_admittance_step pfc_linear_mpc_step)
  if(TARGET test_nodelet_steps_no_allocation)
    target_include_directories(test_nodelet_steps_no_allocation PRIVATE
      ${PROJECT_SOURCE_DIR}/src/nodelets)
  endif()
endif()

# Every scenario (docs/scenarios.md): launch/sim_<name>.launch runs the world and the vehicle
# stacks, scripts/scenario_<name>.py drives and measures it (package pfc_scenario, installed by
# catkin_python_setup() from setup.py), test/sim_<name>.test judges its metrics.json with
# test/scenarios/check_scenario.py (thresholds in the .test file).
set(PFC_SCENARIO_NAMES force_accuracy hover landing leash transport transport_n wall_collision)
# run_transport_n.py: one ROS master per vehicle and one for the world (sim_transport_n).
set(PFC_SCENARIO_PROGRAMS test/scenarios/check_scenario.py scripts/run_transport_n.py)
foreach(scenario ${PFC_SCENARIO_NAMES})
  list(APPEND PFC_SCENARIO_PROGRAMS scripts/scenario_${scenario}.py)
endforeach()
catkin_install_python(PROGRAMS ${PFC_SCENARIO_PROGRAMS}
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# roslaunch with the exit code of a required process that died (scripts/pfc_launch --help).
install(PROGRAMS scripts/pfc_launch DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The checker's rules on bad bounds and metrics, without ROS; the closed-loop rostests need the
# world and the whole vehicle stack.
set(PFC_SCENARIO_NODELETS pfc_world_nodelet pfc_hardware_bridge_nodelet
    pfc_force_estimator_nodelet pfc_linear_mpc_nodelet pfc_admittance_nodelet)
set(PFC_SCENARIO_STACK_BUILT TRUE)
foreach(target ${PFC_SCENARIO_NODELETS})
  if(NOT TARGET ${target})
    message(STATUS "scenario rostests skipped: ${target} is not built")
    set(PFC_SCENARIO_STACK_BUILT FALSE)
  endif()
endforeach()
if(CATKIN_ENABLE_TESTING)
  add_test(NAME test_scenario_checks
    COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/test/scenarios
            -p "test_*.py"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_scenario_checks PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_SOURCE_DIR}/scripts")
  if(PFC_SCENARIO_STACK_BUILT)
    # The closed loops run beside other tests: the world steps only when every vehicle's whole
    # chain has answered (docs/bridge.md), so load slows them but does not change them (what
    # pfc_determinism_transport checks). Each has its own LCM port and rostest its own master.
    foreach(test force_accuracy hover_mocap hover_vi landing leash transport wall_collision)
      add_rostest(test/sim_${test}.test DEPENDENCIES ${PFC_SCENARIO_NODELETS})
    endforeach()
    # Faults in the closed loop (docs/faults.md): short hovers and a transport with a wire break.
    foreach(test dropout lcm_loss rotor_80 gust wind wire_break stack_restart world_restart)
      add_rostest(test/sim_fault_${test}.test DEPENDENCIES ${PFC_SCENARIO_NODELETS})
    endforeach()
    # A restart is an outage in wall time (the stack's or the world's processes are down for
    # it): these two run alone, so that load cannot stretch a respawn past their timeouts.
    foreach(test stack_restart world_restart)
      set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_sim_fault_${test}.test
        PROPERTIES RUN_SERIAL TRUE)
    endforeach()
    # The longest entries start first (ctest -j schedules by COST when it has no timings yet,
    # as on a clean clone); the rest fill the other core around them.
    set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_sim_transport.test PROPERTIES COST 30)
    # Bad starts of a driver (pfc_scenario.stack.start_positions): refused world, unknown vehicle.
    add_rostest(test/scenarios/start_positions.test DEPENDENCIES pfc_world_nodelet)
    # N + 1 ROS masters (world, four vehicles) beside rostest's own, in lockstep like the rest;
    # the longest entry: it starts first.
    add_rostest(test/sim_transport_n.test DEPENDENCIES ${PFC_SCENARIO_NODELETS} pfc_flight_recorder_nodelet)
    set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_sim_transport_n.test
      PROPERTIES COST 120)
    # A refused configuration ends a scenario launch at once, non-zero, naming the key.
    add_test(NAME pfc_refused_launch
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/launch/check_refused_launch.py
              --build ${CMAKE_BINARY_DIR})
    set_tests_properties(pfc_refused_launch PROPERTIES TIMEOUT 300)
    # Bit for bit: a short transport three times (seed 5, seed 5 on a loaded machine, seed 6).
    add_test(NAME pfc_determinism_transport
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/determinism/check_determinism.py
              --build ${CMAKE_BINARY_DIR} --launch sim_transport.launch --seed 5 --end-time 19.0
              --arg scenario_config:=${PROJECT_SOURCE_DIR}/config/scenarios/transport_short.yaml
              --out ${CMAKE_BINARY_DIR}/determinism/transport)
    # Not RUN_SERIAL: what else ctest -j runs beside it only adds to the load it must not feel.
    set_tests_properties(pfc_determinism_transport PROPERTIES TIMEOUT 900 COST 110)
  endif()
endif()

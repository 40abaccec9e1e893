# The paper's closed-loop scenarios in the MuJoCo world (docs/scenarios.md): force accuracy
# (VI-B), wall collision (VI-C), landing (V-D). Launch files, drivers and rostests; they need
# the world, the bridge and the vehicle stack (estimation, mpc, admittance).
catkin_install_python(PROGRAMS
  scripts/scenario_force_accuracy.py
  scripts/scenario_landing.py
  scripts/scenario_wall_collision.py
  test/scenarios/check_paper_scenarios.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(NOT "scenarios" IN_LIST PFC_COMPONENTS)  # else cmake/scenarios.cmake installs it
  install(DIRECTORY scripts/pfc_scenario DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endif()

if(CATKIN_ENABLE_TESTING AND TARGET pfc_world_nodelet AND TARGET pfc_hardware_bridge_nodelet
   AND TARGET pfc_force_estimator_nodelet AND TARGET pfc_linear_mpc_nodelet
   AND TARGET pfc_admittance_nodelet)
  foreach(scenario force_accuracy wall_collision landing)
    add_rostest(test/sim_${scenario}.test
      DEPENDENCIES pfc_world_nodelet pfc_hardware_bridge_nodelet pfc_force_estimator_nodelet
                   pfc_linear_mpc_nodelet pfc_admittance_nodelet)
  endforeach()
endif()

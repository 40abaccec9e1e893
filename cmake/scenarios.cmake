# Scenario drivers (Python) and their rostests: the transport experiment (paper VI-E).
catkin_install_python(PROGRAMS scripts/scenario_transport.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY scripts/pfc_scenario DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
if(CATKIN_ENABLE_TESTING)
  add_rostest(test/sim_transport.test)
endif()

# Flight recorder: in-process rosbag writer nodelet, its core, tests; the sweep tool's
# unittest.
find_package(rosbag_storage REQUIRED)

add_library(pfc_recorder_config src/recorder/recorder_config.cpp)
target_link_libraries(pfc_recorder_config PUBLIC pfc_model)

add_library(pfc_recorder src/recorder/bag_recorder.cpp)
target_include_directories(pfc_recorder SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS})
target_link_libraries(pfc_recorder PUBLIC pfc_recorder_config ${rosbag_storage_LIBRARIES}
                      ${catkin_LIBRARIES})
add_dependencies(pfc_recorder ${PROJECT_NAME}_generate_messages_cpp)

# FlightRecorder nodelet (thin wrapper; target name fixed by nodelets.xml).
add_library(pfc_flight_recorder_nodelet src/nodelets/flight_recorder_nodelet.cpp)
target_link_libraries(pfc_flight_recorder_nodelet pfc_recorder pfc_nodelet_support
                      ${catkin_LIBRARIES})
add_dependencies(pfc_flight_recorder_nodelet ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS pfc_flight_recorder_nodelet pfc_recorder pfc_recorder_config
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(PROGRAMS scripts/soak.py scripts/sweep DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY scripts/sweep_lib DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

pfc_add_gtest(test_recorder
  SOURCES test/recorder/test_bounded_queue.cpp test/recorder/test_recorder_config.cpp
  LIBRARIES pfc_recorder_config)

pfc_add_rostest_gtest(test_flight_recorder_rostest test/flight_recorder.test
  SOURCES test/recorder/flight_recorder_rostest_node.cpp
  LIBRARIES pfc_recorder)
if(CATKIN_ENABLE_TESTING)
  target_include_directories(test_flight_recorder_rostest SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS})
  add_dependencies(test_flight_recorder_rostest pfc_flight_recorder_nodelet)
  # The sweep tool: bad grids, an existing output folder, a hanging run (fake scenario command).
  add_test(NAME pfc_sweep_unittest
    COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/test/sweep -p "test_*.py" -v
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(pfc_sweep_unittest PROPERTIES TIMEOUT 300)
endif()

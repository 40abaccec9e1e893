# rviz: the per-vehicle marker builder (nodelet_support/force_markers.h, ROS messages), the
# VehicleMarkers nodelet (thin; target name fixed by nodelets.xml) and the generated rviz
# config's check. The world's own markers are in the bridge component (pfc_world_nodelet).
add_library(pfc_force_markers src/nodelet_support/force_markers.cpp)
target_link_libraries(pfc_force_markers PUBLIC pfc_model ${catkin_LIBRARIES})
add_dependencies(pfc_force_markers ${PROJECT_NAME}_generate_messages_cpp)

add_library(pfc_vehicle_markers_nodelet src/nodelets/vehicle_markers_nodelet.cpp)
target_link_libraries(pfc_vehicle_markers_nodelet pfc_force_markers pfc_nodelet_support
                      ${catkin_LIBRARIES})
add_dependencies(pfc_vehicle_markers_nodelet ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS pfc_force_markers pfc_vehicle_markers_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

pfc_add_gtest(test_force_markers
  SOURCES test/nodelet_support/test_force_markers.cpp
  LIBRARIES pfc_force_markers)

# The world's markers (src/nodelets/world_markers.cpp, linked into pfc_world_nodelet) on the
# shipped scenes.
if(TARGET pfc_sim)
  pfc_add_gtest(test_world_markers
    SOURCES test/nodelet_support/test_world_markers.cpp src/nodelets/world_markers.cpp
    LIBRARIES pfc_sim ${catkin_LIBRARIES})
endif()

# The rviz configs: rviz/pfc.rviz is the generated transport one; every scenario's parses and
# names only display classes rviz ships.
if(CATKIN_ENABLE_TESTING)
  add_test(NAME test_rviz_config
    COMMAND /usr/bin/python3 -m unittest discover -s ${PROJECT_SOURCE_DIR}/test/rviz -p "test_*.py"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()

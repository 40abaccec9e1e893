# Component "bridge": the LCM hardware link between the MuJoCo world and each vehicle.
#  - pfc_lcm_types: C++ types generated from msg/*.lcm by lcm-gen at build time (header-only).
#  - pfc_bridge: LCM link library without ROS (vehicle side LcmVehicleLink, world side
#    LcmWorldServer with the lockstep bookkeeping, packet and value checks).
#  - pfc_lockstep_world: the world's lockstep runner over the link (bridge::LockstepWorld, no
#    ROS), run by the world nodelet, test_world_lockstep and bench_bridge alike.
#  - pfc_hardware_bridge_nodelet (vehicle manager) and pfc_world_nodelet (world manager); the
#    world side only when the sim component's world core pfc_sim exists.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)

file(GLOB PFC_LCM_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/msg/*.lcm)
# Next to the generated ROS message headers (devel space of this build tree).
set(PFC_LCM_INCLUDE_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
set(PFC_LCM_HEADERS "")
foreach(lcm_file ${PFC_LCM_FILES})
  # One .lcm file may define several structs (ground_truth_t.lcm also defines vehicle_truth_t).
  file(STRINGS ${lcm_file} lcm_structs REGEX "^[ \t]*struct[ \t]+[A-Za-z0-9_]+")
  set(outputs "")
  foreach(line ${lcm_structs})
    string(REGEX REPLACE "^[ \t]*struct[ \t]+([A-Za-z0-9_]+).*" "\\1" struct_name "${line}")
    list(APPEND outputs ${PFC_LCM_INCLUDE_DIR}/pfc_lcm/${struct_name}.hpp)
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-hpath ${PFC_LCM_INCLUDE_DIR} ${lcm_file}
    DEPENDS ${lcm_file}
    COMMENT "lcm-gen -x ${lcm_file}"
    VERBATIM)
  list(APPEND PFC_LCM_HEADERS ${outputs})
endforeach()
add_custom_target(pfc_lcm_generate DEPENDS ${PFC_LCM_HEADERS})
add_library(pfc_lcm_types INTERFACE)
# PFC_LCM_INCLUDE_DIR is the devel space's include dir, which catkin's message generation already
# puts on every target's include path; this target carries the generation step and LCM itself.
target_link_libraries(pfc_lcm_types INTERFACE PkgConfig::LCM)
add_dependencies(pfc_lcm_types pfc_lcm_generate)

# --- LCM link library (no ROS) ----------------------------------------------------------------
add_library(pfc_bridge
  src/bridge/lcm_channels.cpp
  src/bridge/lcm_decode.cpp
  src/bridge/lcm_poll.cpp
  src/bridge/lcm_url_policy.cpp
  src/bridge/lcm_vehicle_link.cpp
  src/bridge/lcm_world_server.cpp
  src/bridge/message_checks.cpp
  src/bridge/sequence_tracker.cpp
  src/bridge/stream_order.cpp)
target_include_directories(pfc_bridge PUBLIC include)
target_link_libraries(pfc_bridge PUBLIC pfc_lcm_types pfc_model)
add_dependencies(pfc_bridge pfc_lcm_generate)

pfc_add_gtest(test_bridge_link
  SOURCES test/bridge/test_foreign_packets.cpp test/bridge/test_lcm_decode.cpp test/bridge/test_lcm_link.cpp
          test/bridge/test_message_checks.cpp test/bridge/test_sequence_tracker.cpp
          test/bridge/test_stream_order.cpp
  LIBRARIES pfc_bridge)

# --- vehicle side nodelet ---------------------------------------------------------------------
add_library(pfc_hardware_bridge_nodelet src/nodelets/hardware_bridge_nodelet.cpp)
target_link_libraries(pfc_hardware_bridge_nodelet pfc_bridge pfc_nodelet_support ${catkin_LIBRARIES})
add_dependencies(pfc_hardware_bridge_nodelet ${PROJECT_NAME}_generate_messages_cpp)

set(PFC_BRIDGE_TARGETS pfc_bridge pfc_hardware_bridge_nodelet)

# --- world side nodelet (needs the sim component's world core) -------------------------------
if(TARGET pfc_sim)
  add_library(pfc_lockstep_world src/bridge/lockstep_world.cpp)
  target_include_directories(pfc_lockstep_world PUBLIC include)
  target_link_libraries(pfc_lockstep_world PUBLIC pfc_bridge pfc_sim)
  add_library(pfc_world_nodelet src/nodelets/mujoco_world_nodelet.cpp
    src/nodelets/world_launch_overrides.cpp src/nodelets/world_markers.cpp
    src/nodelets/world_truth_publisher.cpp)
  target_link_libraries(pfc_world_nodelet pfc_lockstep_world pfc_nodelet_support ${catkin_LIBRARIES})
  add_dependencies(pfc_world_nodelet ${PROJECT_NAME}_generate_messages_cpp)
  list(APPEND PFC_BRIDGE_TARGETS pfc_lockstep_world pfc_world_nodelet)
  pfc_add_gtest(test_world_lockstep
    SOURCES test/bridge/test_world_lockstep.cpp test/bridge/test_lockstep_world.cpp
      test/bridge/test_link_faults.cpp test/bridge/test_world_restart.cpp
    LIBRARIES pfc_lockstep_world)
  pfc_add_benchmark(bench_bridge SOURCES test/bridge/bench_bridge.cpp LIBRARIES pfc_lockstep_world)
  if(CATKIN_ENABLE_TESTING)
    pfc_add_rostest_gtest(test_world_bridge test/world_bridge.test
      SOURCES test/bridge/test_world_bridge.cpp LIBRARIES pfc_model)
    add_dependencies(test_world_bridge pfc_world_nodelet pfc_hardware_bridge_nodelet)
    # It checks 100 Hz real-time pacing: `make test` (ctest -j) runs it alone.
    set_tests_properties(_ctest_${PROJECT_NAME}_rostest_test_world_bridge.test
      PROPERTIES RUN_SERIAL TRUE)
    pfc_add_rostest_gtest(test_world_bridge_bad_input test/world_bridge_bad_input.test
      SOURCES test/bridge/test_world_bridge_bad_input.cpp LIBRARIES pfc_bridge pfc_model)
    add_dependencies(test_world_bridge_bad_input pfc_world_nodelet pfc_hardware_bridge_nodelet)
    pfc_add_rostest_gtest(test_world_restore_refusal test/world_restore_refusal.test
      SOURCES test/bridge/test_world_restore_refusal.cpp LIBRARIES pfc_lockstep_world)
    add_dependencies(test_world_restore_refusal pfc_world_nodelet)
  endif()
else()
  message(STATUS "bridge: target pfc_sim not defined (sim component absent): pfc_world_nodelet skipped")
endif()

install(TARGETS ${PFC_BRIDGE_TARGETS}
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The lcm-gen headers are generated into the devel space, so they install from there.
#catkin_lint: ignore_once external_directory
install(DIRECTORY ${PFC_LCM_INCLUDE_DIR}/pfc_lcm DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})

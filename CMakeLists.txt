cmake_minimum_required(VERSION 3.16)
project(passive_force_control)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  #catkin_lint: ignore_once global_var_collision
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs diagnostic_updater geometry_msgs message_generation nav_msgs nodelet pluginlib
  roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2 tf2_eigen tf2_geometry_msgs tf2_ros
  trajectory_msgs visualization_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
# The scenario drivers' Python package pfc_scenario (setup.py; scripts/pfc_scenario).
catkin_python_setup()

# Every .msg in msg/ is generated; components add their own files there.
add_message_files(DIRECTORY msg)
generate_messages(DEPENDENCIES geometry_msgs std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES pfc_model
  CATKIN_DEPENDS diagnostic_msgs diagnostic_updater geometry_msgs message_runtime nav_msgs nodelet
                 pluginlib roscpp rosgraph_msgs sensor_msgs std_msgs std_srvs tf2 tf2_eigen
                 tf2_geometry_msgs tf2_ros trajectory_msgs visualization_msgs
  DEPENDS EIGEN3)

include_directories(include ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIRS})

# --- helpers shared by the components ---------------------------------------------------------
#catkin_lint: ignore_once global_var_collision
set(PFC_BENCHMARKS "" CACHE INTERNAL "benchmark binaries run by make bench")
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  find_package(GTest REQUIRED)
endif()
find_package(benchmark QUIET)

# pfc_add_gtest(name SOURCES ... LIBRARIES ...): a plain gtest binary run by ctest.
function(pfc_add_gtest name)
  if(NOT CATKIN_ENABLE_TESTING)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  catkin_add_gtest(${name} ${ARG_SOURCES} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} ${ARG_LIBRARIES} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# pfc_add_rostest_gtest(name test_file SOURCES ... LIBRARIES ...): a gtest node run by rostest.
function(pfc_add_rostest_gtest name test_file)
  if(NOT CATKIN_ENABLE_TESTING)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_rostest_gtest(${name} ${test_file} ${ARG_SOURCES})
  target_link_libraries(${name} ${ARG_LIBRARIES} ${catkin_LIBRARIES} GTest::gtest)
  add_dependencies(${name} ${PROJECT_NAME}_generate_messages_cpp)
  target_compile_definitions(${name} PRIVATE PFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()

# pfc_add_benchmark(name SOURCES ... LIBRARIES ...): a Google Benchmark binary for make bench.
function(pfc_add_benchmark name)
  if(NOT benchmark_FOUND)
    message(WARNING "libbenchmark-dev not found: ${name} is not built")
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  # Not part of `make build`/`make test`: `make bench` builds the target `benchmarks`.
  add_executable(${name} EXCLUDE_FROM_ALL ${ARG_SOURCES})
  if(NOT TARGET benchmarks)
    add_custom_target(benchmarks)
  endif()
  add_dependencies(benchmarks ${name})
  target_link_libraries(${name} ${ARG_LIBRARIES} benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PFC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
  set(PFC_BENCHMARKS ${PFC_BENCHMARKS} ${name} CACHE INTERNAL "")
endfunction()

# --- vehicle model library (no ROS) -----------------------------------------------------------
add_library(pfc_model
  src/model/firefly_dynamics.cpp
  src/model/firefly_parameters.cpp
  src/model/layered_config.cpp
  src/model/parameter_reader.cpp
  src/model/quaternion_utils.cpp
  src/model/rotor_allocation.cpp)
target_link_libraries(pfc_model PUBLIC yaml-cpp)

pfc_add_gtest(test_model
  SOURCES test/model/test_rotor_allocation.cpp test/model/test_firefly_dynamics.cpp
          test/model/test_quaternion_utils.cpp test/model/test_firefly_parameters.cpp
          test/model/test_layered_config.cpp
  LIBRARIES pfc_model)
pfc_add_benchmark(bench_model SOURCES benchmarks/bench_model.cpp LIBRARIES pfc_model)

# --- what every nodelet does the same way (ROS): odometry conversion, config, diagnostics -------
add_library(pfc_nodelet_support
  src/nodelet_support/nodelet_support.cpp
  src/nodelet_support/odometry_conversion.cpp
  src/nodelet_support/parameter_writer.cpp
  src/nodelet_support/shared_callback_queue.cpp
  src/nodelet_support/trajectory_conversion.cpp)
target_link_libraries(pfc_nodelet_support PUBLIC pfc_model ${catkin_LIBRARIES})
pfc_add_gtest(test_nodelet_support
  SOURCES test/nodelet_support/test_odometry_conversion.cpp test/nodelet_support/test_worker_thread.cpp
          test/nodelet_support/test_trajectory_conversion.cpp
  LIBRARIES pfc_nodelet_support)

# The nodelet loader that also notices a restarted manager (launch/include/*.launch.xml).
add_executable(pfc_nodelet_loader src/nodelets/nodelet_loader_main.cpp)
target_link_libraries(pfc_nodelet_loader ${catkin_LIBRARIES})
install(TARGETS pfc_nodelet_loader RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- components, one file each (estimation, world, controllers) ------------------------------
# PFC_COMPONENTS selects which to build (all by default); each is cmake/<name>.cmake.
#catkin_lint: ignore_once global_var_collision
set(PFC_COMPONENTS "estimation;sim;bridge;mpc;admittance;scenarios;recorder" CACHE STRING "components to build")
foreach(component ${PFC_COMPONENTS})
  include(${PROJECT_SOURCE_DIR}/cmake/${component}.cmake OPTIONAL)
endforeach()
# Short libFuzzer run of test/fuzz in ctest (clang-14 only); make fuzz / make sanitize run more.
include(${PROJECT_SOURCE_DIR}/cmake/fuzz.cmake)

# rviz: the per-vehicle markers nodelet and its marker builder (always built: the vehicle stack
# loads it when markers:=true).
include(${PROJECT_SOURCE_DIR}/cmake/visualization.cmake)

# Onboard-stack benchmark, probe nodelet and replay tool: after the components,
# whose targets it uses.
include(${PROJECT_SOURCE_DIR}/cmake/perf.cmake)

# The loader follows a restarted manager: a rostest with a respawning manager (needs the markers
# nodelet of visualization.cmake).
if(TARGET pfc_vehicle_markers_nodelet)
  pfc_add_rostest_gtest(test_loader_restart test/nodelet_loader/nodelet_loader_restart.test
    SOURCES test/nodelet_loader/test_loader_restart_node.cpp)
  if(TARGET test_loader_restart)
    add_dependencies(test_loader_restart pfc_nodelet_loader pfc_vehicle_markers_nodelet)
  endif()
  # Its ~watch_period refusals: the test node runs the loader binary itself.
  pfc_add_rostest_gtest(test_loader_bad_params test/nodelet_loader/nodelet_loader_bad_params.test
    SOURCES test/nodelet_loader/test_loader_bad_params_node.cpp)
  if(TARGET test_loader_bad_params)
    add_dependencies(test_loader_bad_params pfc_nodelet_loader pfc_vehicle_markers_nodelet)
    target_compile_definitions(test_loader_bad_params PRIVATE
      PFC_NODELET_LOADER="$<TARGET_FILE:pfc_nodelet_loader>")
  endif()
endif()

# --- install ----------------------------------------------------------------------------------
install(TARGETS pfc_model pfc_nodelet_support
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch rviz sim DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelets.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

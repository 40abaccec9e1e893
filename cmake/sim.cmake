# MuJoCo world core (no ROS): models in sim/models, core in src/sim, tests in test/sim.
find_package(mujoco REQUIRED)

add_library(pfc_sim
  src/sim/autopilot.cpp
  src/sim/checkpoint_io.cpp
  src/sim/estimator_stand_in.cpp
  src/sim/fault_schedule.cpp
  src/sim/imu_attitude.cpp
  src/sim/mujoco_handlers.cpp
  src/sim/mujoco_world.cpp
  src/sim/noise_source.cpp
  src/sim/rotor_forces.cpp
  src/sim/scene_generator.cpp
  src/sim/world_checkpoint.cpp
  src/sim/world_config.cpp)
# Include directories (include/, Eigen) come with pfc_model.
target_link_libraries(pfc_sim PUBLIC pfc_model mujoco::mujoco)
install(TARGETS pfc_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

pfc_add_gtest(test_sim
  SOURCES test/sim/test_autopilot.cpp test/sim/test_bad_input.cpp test/sim/test_checkpoint.cpp
          test/sim/test_cross_check.cpp
          test/sim/test_determinism.cpp test/sim/test_faults.cpp test/sim/test_imperfections.cpp test/sim/test_stand_ins.cpp
          test/sim/test_transport_scene.cpp
          test/sim/test_world_physics.cpp
  LIBRARIES pfc_sim)

pfc_add_benchmark(bench_world SOURCES benchmarks/bench_world.cpp LIBRARIES pfc_sim)

# Offscreen renderer: EGL surfaceless only (one GL loader per binary: with two MuJoCo picks EGL and fails).
find_library(PFC_EGL_LIBRARY EGL)
find_library(PFC_LODEPNG_LIBRARY lodepng)
find_path(PFC_LODEPNG_INCLUDE lodepng.h)
if(PFC_EGL_LIBRARY AND PFC_LODEPNG_LIBRARY AND PFC_LODEPNG_INCLUDE)
  add_executable(pfc_render_scene src/sim/tools/render_scene.cpp)
  target_include_directories(pfc_render_scene PRIVATE ${PFC_LODEPNG_INCLUDE})
  target_link_libraries(pfc_render_scene pfc_sim ${PFC_EGL_LIBRARY} ${PFC_LODEPNG_LIBRARY})
  set_target_properties(pfc_render_scene PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_BIN_DESTINATION})
  install(TARGETS pfc_render_scene RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  if(CATKIN_ENABLE_TESTING)
    # Renders the wall scene offscreen; the PNG must exist and be non-trivial afterwards.
    add_test(NAME pfc_render_scene_wall
      COMMAND ${CMAKE_COMMAND} -DRENDER=$<TARGET_FILE:pfc_render_scene>
              -DSCENE=${PROJECT_SOURCE_DIR}/config/scenes/wall.yaml
              -DOUT=${CMAKE_BINARY_DIR}/test_results/render_wall.png
              -P ${PROJECT_SOURCE_DIR}/test/sim/check_render.cmake)
  endif()
else()
  message(WARNING "libegl-dev or liblodepng-dev missing: pfc_render_scene is not built")
endif()

# MuJoCo world core (no ROS): models in sim/models, core in src/sim, tests in test/sim.
find_package(mujoco REQUIRED)

add_library(pfc_sim
  src/sim/world_config.cpp
  src/sim/noise_source.cpp
  src/sim/rotor_forces.cpp
  src/sim/autopilot.cpp
  src/sim/estimator_stand_in.cpp
  src/sim/mujoco_handlers.cpp
  src/sim/mujoco_world.cpp
  src/sim/scene_generator.cpp)
target_include_directories(pfc_sim PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(pfc_sim PUBLIC pfc_model mujoco::mujoco)
install(TARGETS pfc_sim
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

pfc_add_gtest(test_sim
  SOURCES test/sim/test_cross_check.cpp test/sim/test_world_physics.cpp test/sim/test_autopilot.cpp
          test/sim/test_determinism.cpp test/sim/test_bad_input.cpp
          test/sim/test_stand_ins.cpp
  LIBRARIES pfc_sim)

pfc_add_benchmark(bench_world SOURCES benchmarks/bench_world.cpp LIBRARIES pfc_sim)

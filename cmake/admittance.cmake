# Admittance controller with its finite state machine and collision safety (paper V, issue 6):
# the core library (no ROS), the nodelet, unit tests, rostests and the benchmark.

add_library(pfc_admittance
  src/control/admittance_parameters.cpp
  src/control/admittance_axis.cpp
  src/control/admittance_fsm.cpp
  src/control/admittance_controller.cpp
  src/control/admittance_desired_trajectory.cpp)
target_include_directories(pfc_admittance PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(pfc_admittance PUBLIC pfc_model)

pfc_add_gtest(test_admittance
  SOURCES test/admittance/test_admittance_axis.cpp test/admittance/test_admittance_fsm.cpp
          test/admittance/test_admittance_parameters.cpp
          test/admittance/test_admittance_desired_trajectory.cpp
  LIBRARIES pfc_admittance)

pfc_add_benchmark(bench_admittance SOURCES benchmarks/bench_admittance.cpp
  LIBRARIES pfc_admittance)

install(TARGETS pfc_admittance
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

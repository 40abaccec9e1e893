# Component "mpc": linear MPC position and attitude controller (Kamel et al. style).
#  - pfc_linear_mpc: core library without ROS (model, condensed QP, qpOASES and ProxQP adapters,
#    disturbance observer, references).
#  - pfc_linear_mpc_nodelet: passive_force_control::LinearMpcNodelet.
# Solvers come from PyPI wheels installed by scripts/deps.d/qp_solver.sh into .deps/prefix,
# which the Makefile puts on CMAKE_PREFIX_PATH (also searched here directly for plain catkin).
set(PFC_MPC_PREFIX_HINTS ${PROJECT_SOURCE_DIR}/.deps/prefix ${PROJECT_SOURCE_DIR}/.deps/pip/cmeel.prefix)
find_package(qpOASES 3.2 CONFIG QUIET HINTS ${PFC_MPC_PREFIX_HINTS})
find_path(PROXSUITE_INCLUDE_DIR proxsuite/proxqp/dense/dense.hpp
  HINTS ${PFC_MPC_PREFIX_HINTS} PATH_SUFFIXES include)
if(NOT qpOASES_FOUND OR NOT PROXSUITE_INCLUDE_DIR)
  message(FATAL_ERROR "mpc: qpOASES and/or ProxQP not found; run `make deps` "
                      "(scripts/deps.d/qp_solver.sh installs them into .deps/)")
endif()

add_library(pfc_qpoases SHARED IMPORTED)
set_target_properties(pfc_qpoases PROPERTIES
  IMPORTED_LOCATION ${qpOASES_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${qpOASES_INCLUDE_DIR})

add_library(pfc_linear_mpc
  src/mpc/linear_mpc.cpp
  src/mpc/linear_mpc_disturbance_observer.cpp
  src/mpc/linear_mpc_failsafe.cpp
  src/mpc/linear_mpc_model.cpp
  src/mpc/linear_mpc_parameters.cpp
  src/mpc/linear_mpc_proxqp_solver.cpp
  src/mpc/linear_mpc_qpoases_solver.cpp
  src/mpc/linear_mpc_reference.cpp
  src/mpc/linear_mpc_supervisor.cpp
  src/mpc/reference_pairing.cpp)
target_include_directories(pfc_linear_mpc PUBLIC include)
# ProxQP is header-only; its include dir is private to keep its headers out of ours.
target_include_directories(pfc_linear_mpc SYSTEM PRIVATE ${PROXSUITE_INCLUDE_DIR})
target_link_libraries(pfc_linear_mpc PUBLIC pfc_model PRIVATE pfc_qpoases)
# The full path of libqpOASES.so outside the system dirs puts .deps/prefix/lib on the RPATH.
set_target_properties(pfc_linear_mpc PROPERTIES BUILD_RPATH ${qpOASES_LIBRARY_DIR}
  INSTALL_RPATH ${qpOASES_LIBRARY_DIR})

pfc_add_gtest(test_linear_mpc
  SOURCES test/mpc/test_linear_mpc.cpp test/mpc/test_linear_mpc_parameters.cpp
          test/mpc/test_linear_mpc_admittance.cpp
  LIBRARIES pfc_linear_mpc)
pfc_add_gtest(test_linear_mpc_supervisor
  SOURCES test/mpc/test_linear_mpc_supervisor.cpp
  LIBRARIES pfc_linear_mpc)
pfc_add_gtest(test_reference_pairing
  SOURCES test/mpc/test_reference_pairing.cpp
  LIBRARIES pfc_linear_mpc)
pfc_add_gtest(test_linear_mpc_allocation
  SOURCES test/mpc/test_linear_mpc_allocation.cpp test/support/allocation_counter.cpp
          test/support/allocation_counter_malloc.cpp
  LIBRARIES pfc_linear_mpc)

pfc_add_benchmark(bench_mpc SOURCES benchmarks/bench_mpc.cpp LIBRARIES pfc_linear_mpc)

# --- nodelet ------------------------------------------------------------------------------------
# Its per-message work on the chain without roscpp and its messages (static: carried by the
# nodelet, linked by test_nodelet_steps_no_allocation).
add_library(pfc_linear_mpc_step STATIC src/nodelets/linear_mpc_messages.cpp
  src/nodelets/linear_mpc_step.cpp)
set_target_properties(pfc_linear_mpc_step PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pfc_linear_mpc_step pfc_linear_mpc pfc_nodelet_support ${catkin_LIBRARIES})
add_dependencies(pfc_linear_mpc_step ${PROJECT_NAME}_generate_messages_cpp)
add_library(pfc_linear_mpc_nodelet src/nodelets/linear_mpc_configuration.cpp
  src/nodelets/linear_mpc_nodelet.cpp)
target_link_libraries(pfc_linear_mpc_nodelet pfc_linear_mpc_step pfc_linear_mpc
  pfc_nodelet_support ${catkin_LIBRARIES})
add_dependencies(pfc_linear_mpc_nodelet ${PROJECT_NAME}_generate_messages_cpp)

install(TARGETS pfc_linear_mpc pfc_linear_mpc_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

pfc_add_rostest_gtest(test_linear_mpc_nodelet test/mpc/linear_mpc_nodelet.test
  SOURCES test/mpc/test_linear_mpc_nodelet.cpp)
pfc_add_rostest_gtest(test_linear_mpc_bad_config test/mpc/linear_mpc_bad_config.test
  SOURCES test/mpc/test_linear_mpc_bad_config.cpp)

# Attitude-model identification from the MuJoCo world (needs the sim component).
if(TARGET pfc_sim)
  pfc_add_gtest(test_mpc_attitude_identification
    SOURCES test/mpc/test_attitude_identification.cpp
    LIBRARIES pfc_linear_mpc pfc_sim)
endif()

# The closed loop in the MuJoCo world (sim_hover) is a scenario: cmake/scenarios.cmake.

# The whole vehicle chain in lockstep (estimator -> admittance -> MPC), docs/bridge.md.
pfc_add_rostest_gtest(test_chain_lockstep test/determinism/chain_lockstep.test
  SOURCES test/determinism/test_chain_lockstep.cpp)

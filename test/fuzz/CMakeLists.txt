# libFuzzer harnesses (scripts/fuzz.sh, `make fuzz`, ctest entry pfc_fuzz_short). A project of
# its own, built with clang (-fsanitize=fuzzer needs it) from the same sources as the package,
# without ROS: the decoders, message checks, parameter readers and scene loading are ROS-free.
# Every source is built with ASan + UBSan (any report aborts the run), the harnesses link
# libFuzzer's main.
cmake_minimum_required(VERSION 3.16)
project(pfc_fuzz CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz harnesses need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()
get_filename_component(PFC_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(mujoco REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
find_program(LCM_GEN_EXECUTABLE lcm-gen REQUIRED)

set(PFC_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_compile_options(-g -O1 ${PFC_SANITIZE} -fsanitize=fuzzer-no-link)
add_link_options(${PFC_SANITIZE})

# The lcm-gen C++ types, as the package generates them (cmake/bridge.cmake).
set(LCM_OUT ${CMAKE_BINARY_DIR}/lcm)
file(GLOB LCM_FILES ${PFC_ROOT}/msg/*.lcm)
add_custom_command(OUTPUT ${LCM_OUT}/pfc_lcm/.stamp
  COMMAND ${LCM_GEN_EXECUTABLE} -x --cpp-hpath ${LCM_OUT} ${LCM_FILES}
  COMMAND ${CMAKE_COMMAND} -E touch ${LCM_OUT}/pfc_lcm/.stamp
  DEPENDS ${LCM_FILES} VERBATIM)
add_custom_target(fuzz_lcm_types DEPENDS ${LCM_OUT}/pfc_lcm/.stamp)

file(GLOB MODEL_SOURCES ${PFC_ROOT}/src/model/*.cpp)
file(GLOB SIM_SOURCES CONFIGURE_DEPENDS ${PFC_ROOT}/src/sim/*.cpp)
add_library(fuzz_pfc STATIC
  ${MODEL_SOURCES}
  ${SIM_SOURCES}
  ${PFC_ROOT}/src/bridge/lcm_decode.cpp
  ${PFC_ROOT}/src/bridge/lcm_url_policy.cpp
  ${PFC_ROOT}/src/bridge/message_checks.cpp
  ${PFC_ROOT}/src/admittance/admittance_parameters.cpp
  ${PFC_ROOT}/src/mpc/linear_mpc_parameters.cpp
  ${PFC_ROOT}/src/estimation/force_estimator_parameters.cpp)
add_dependencies(fuzz_pfc fuzz_lcm_types)
target_include_directories(fuzz_pfc PUBLIC ${PFC_ROOT}/include ${LCM_OUT} ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(fuzz_pfc PUBLIC yaml-cpp mujoco::mujoco PkgConfig::LCM)
target_compile_definitions(fuzz_pfc PUBLIC PFC_SOURCE_DIR="${PFC_ROOT}")

# One binary per harness: test/fuzz/fuzz_<name>.cpp, seeds in test/fuzz/<name>/.
set(PFC_FUZZERS lcm_decode message_checks firefly_parameters force_estimator_parameters
    admittance_parameters linear_mpc_parameters layered_config world_config scene_generator
    world_checkpoint)
foreach(name ${PFC_FUZZERS})
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} fuzz_pfc)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
# Writes the binary seeds of lcm_decode and message_checks (encoded valid messages).
add_executable(fuzz_make_seeds ${CMAKE_CURRENT_SOURCE_DIR}/make_seeds.cpp)
target_link_libraries(fuzz_make_seeds fuzz_pfc)
target_compile_options(fuzz_make_seeds PRIVATE -fno-sanitize=fuzzer-no-link)

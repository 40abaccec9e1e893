# Short libFuzzer run in ctest (pfc_fuzz_short): every harness of test/fuzz for FUZZ_SECONDS
# (default 3 s) in <build>/fuzz, when clang-14 with libFuzzer is installed. `make fuzz` runs the
# same harnesses longer (scripts/fuzz.sh).
if(NOT CATKIN_ENABLE_TESTING OR PFC_SANITIZE)
  return()
endif()
find_program(PFC_CLANGXX clang++-14)
if(PFC_CLANGXX)
  #catkin_lint: ignore_once global_var_collision
  set(PFC_FUZZ_SECONDS 3 CACHE STRING "seconds per fuzz harness in ctest")
  add_test(NAME pfc_fuzz_short
    COMMAND ${CMAKE_COMMAND} -E env FUZZ_SECONDS=${PFC_FUZZ_SECONDS}
            FUZZ_BUILD_DIR=${CMAKE_BINARY_DIR}/fuzz bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh)
  set_tests_properties(pfc_fuzz_short PROPERTIES TIMEOUT 840 COST 50)
else()
  message(STATUS "clang++-14 not found: no pfc_fuzz_short test (apt-get install clang-14 libfuzzer-14-dev)")
endif()

# The three libFuzzer targets (clang, with ASan and UBSan: -DBUOY_FUZZ=ON), and their short
# runs in the test suite (label fuzz): each target runs its committed corpus and then a fixed
# number of mutated inputs from a fixed seed (run_fuzzer.sh), so that a crash fails the suite.
# `make fuzz` runs them for longer.
set(BUOY_FUZZ_RUNS_scene 10000)
set(BUOY_FUZZ_RUNS_world 4000)
set(BUOY_FUZZ_RUNS_mesh 5000)
foreach(fuzzer scene world mesh)
  add_executable(buoy_${fuzzer}_fuzzer ${fuzzer}_fuzzer.cpp)
  target_link_libraries(buoy_${fuzzer}_fuzzer PRIVATE Buoy::io nlohmann_json::nlohmann_json)
  target_link_options(buoy_${fuzzer}_fuzzer PRIVATE -fsanitize=fuzzer)
  if(BUOY_BUILD_TESTS)
    add_test(NAME fuzz.${fuzzer}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:buoy_${fuzzer}_fuzzer>
                     -runs=${BUOY_FUZZ_RUNS_${fuzzer}})
    # One thread: two fuzzers share the two cores under ctest -j2.
    set_tests_properties(fuzz.${fuzzer} PROPERTIES LABELS fuzz TIMEOUT 600
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
  endif()
endforeach()

include(GoogleTest)

# ctest runs tests side by side, each with its own OpenMP team: spinning idle workers would
# then starve the other test's threads (the suite took 4 to 6 times longer).
set(BUOY_TEST_ENV "OMP_WAIT_POLICY=passive")

find_program(SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
# The docs' relative links resolve (files, folders, headings), and the check finds broken ones.
add_test(NAME docs.links COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
                                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.links_self_test
         COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py --self-test)
set_tests_properties(docs.links docs.links_self_test PROPERTIES LABELS docs TIMEOUT 60)
# Every file of bench/results/ follows the one schema (bench/results_schema.py).
add_test(NAME docs.bench_results COMMAND ${SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/bench/results_table.py --check)
add_test(NAME docs.bench_results_self_test
         COMMAND ${SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/bench/results_table.py --self-test)
set_tests_properties(docs.bench_results docs.bench_results_self_test PROPERTIES LABELS docs TIMEOUT 60)

# The layering (src/CMakeLists.txt): no include goes up a layer, no folders include each other
# in a circle, the core includes nothing of GL, windows or the command line; and the check
# itself refuses trees that break those rules.
add_test(NAME layers.check COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py
                                   ${PROJECT_SOURCE_DIR})
add_test(NAME layers.self_test COMMAND ${SYSTEM_PYTHON}
                                       ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers.py --self-test)
set_tests_properties(layers.check layers.self_test PROPERTIES LABELS layers TIMEOUT 60)

# The installed package and a program built out of tree against it, both ways
# (find_package(Buoy) and pkg-config): tests/install/consumer.sh.
add_test(NAME install.consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.sh
                                       ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 300)

# The Python module (pytest from Debian, /usr/bin/python3): Release only.
if(BUOY_BUILD_PYTHON AND NOT BUOY_INSTRUMENTED)
  set(BUOY_PYTHON_TEST_ENV "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
      "BUOY_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "OMP_WAIT_POLICY=passive")
  if(BUOY_BUILD_APP)
    list(APPEND BUOY_PYTHON_TEST_ENV "BUOY_CLI=$<TARGET_FILE:buoy_cli>")
  endif()
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES LABELS python ENVIRONMENT "${BUOY_PYTHON_TEST_ENV}"
                       TIMEOUT 600)
endif()

# Fast unit tests (label unit): run in Release and again under AddressSanitizer + UBSan.
add_executable(buoy_unit_tests kernels_test.cpp grid_test.cpp scene_test.cpp continuity_test.cpp
               reproducibility_test.cpp io_test.cpp world_test.cpp
               bodies_test.cpp simd_test.cpp dfsph_unit_test.cpp fuzz_replay_test.cpp
               tank_motion_test.cpp loads_test.cpp execution_options_test.cpp api_test.cpp
               resource_limits_test.cpp probes_test.cpp viscosity_switch_test.cpp)
target_link_libraries(buoy_unit_tests PRIVATE Buoy::io GTest::gtest_main)
target_include_directories(buoy_unit_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(buoy_unit_tests PRIVATE BUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(buoy_unit_tests PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT ${BUOY_TEST_ENV}
                     DISCOVERY_TIMEOUT 60)

# What the core and io link, and what a program on them links: no GL, EGL, X11, GLFW, epoxy or
# ImGui, read from CMake's link interface of the libraries, the unit tests' link line
# (Makefile generator) and ldd; and the check refuses such links when it sees them.
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/core_io_link_interface.txt CONTENT
"buoy_core: $<TARGET_PROPERTY:buoy_core,LINK_LIBRARIES>
buoy_core interface: $<TARGET_PROPERTY:buoy_core,INTERFACE_LINK_LIBRARIES>
buoy_io: $<TARGET_PROPERTY:buoy_io,LINK_LIBRARIES>
buoy_io interface: $<TARGET_PROPERTY:buoy_io,INTERFACE_LINK_LIBRARIES>
")
add_test(NAME layers.links
         COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_links.py
                 ${CMAKE_CURRENT_BINARY_DIR}/core_io_link_interface.txt
                 ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/buoy_unit_tests.dir/link.txt
                 $<TARGET_FILE:buoy_unit_tests>)
add_test(NAME layers.links_self_test
         COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_links.py --self-test)
set_tests_properties(layers.links layers.links_self_test PROPERTIES LABELS layers TIMEOUT 60)

# Physics validation against experiment and textbook values: Release only (minutes under ASan).
if(NOT BUOY_INSTRUMENTED)
  add_executable(buoy_validation_tests hydrostatic_test.cpp dam_break_test.cpp buchner_test.cpp
                 surface_tension_test.cpp archimedes_test.cpp dfsph_test.cpp
                 sloshing_test.cpp loads_bodies_test.cpp drop_oscillation_test.cpp)
  target_link_libraries(buoy_validation_tests PRIVATE Buoy::io GTest::gtest_main)
  target_compile_definitions(buoy_validation_tests PRIVATE BUOY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # One thread each (so no wait policy is needed): ctest runs two of these long tests side by
  # side on the two cores, and two teams of two threads on two cores spend their time in
  # barriers (results are the same for any thread count, tests/reproducibility_test.cpp).
  # A test whose name ends in KnownGap holds an unmet tolerance's figure within a band (the
  # target named in the test and in docs/validation.md): label known-gap, not validation.
  # These run for minutes: a COST above the unit tests' makes ctest start them first on a fresh
  # tree (one with no timing record), so that the last of them does not run alone at the end.
  gtest_discover_tests(buoy_validation_tests TEST_FILTER "-*KnownGap"
                       PROPERTIES LABELS validation TIMEOUT 1800 COST 100
                       ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
  gtest_discover_tests(buoy_validation_tests TEST_FILTER "*KnownGap"
                       PROPERTIES LABELS known-gap TIMEOUT 1800 COST 100
                       ENVIRONMENT OMP_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endif()

if(BUOY_BUILD_APP)
  # Every buoy command line the README and the docs quote: options that exist, concrete lines
  # that run (tests/docs/check_commands.py), and the check finds those that do not. Release
  # only: the docs label is not the sanitizer tree's.
  if(NOT BUOY_INSTRUMENTED)
    add_test(NAME docs.commands COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_commands.py
                                        $<TARGET_FILE:buoy_cli> ${PROJECT_SOURCE_DIR})
    add_test(NAME docs.commands_self_test
             COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_commands.py --self-test)
    set_tests_properties(docs.commands docs.commands_self_test PROPERTIES LABELS docs TIMEOUT 600
                         ENVIRONMENT ${BUOY_TEST_ENV})
  endif()
  # The command itself: exit codes and messages, Ctrl-C, output read back by VTK's own reader.
  add_test(NAME cli.bad_scenes COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad_scenes.sh $<TARGET_FILE:buoy_cli>)
  add_test(NAME cli.interrupt COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.vtk_reader COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/vtk_reader.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.blow_up COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/blow_up.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.progress COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/progress.sh $<TARGET_FILE:buoy_cli>)
  add_test(NAME cli.bench COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.bodies_output COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/bodies_output.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.threads_bitwise COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/threads_bitwise.sh $<TARGET_FILE:buoy_cli>)
  add_test(NAME cli.resume COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/resume.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  add_test(NAME cli.disk_space COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_space.sh $<TARGET_FILE:buoy_cli>)
  add_test(NAME cli.render COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/render.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
  set_tests_properties(cli.bad_scenes cli.interrupt cli.vtk_reader cli.blow_up cli.progress cli.bench cli.threads_bitwise cli.bodies_output
                       cli.render cli.resume cli.disk_space
                       PROPERTIES LABELS cli TIMEOUT 600 ENVIRONMENT ${BUOY_TEST_ENV}
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Mesa's software rasteriser keeps a few small allocations to the end and unloads its driver
  # at eglTerminate, so LeakSanitizer reports them against unknown frames that no suppression
  # can name: leak checks are off for the rendering test alone; ASan's memory checks stay on.
  set_tests_properties(cli.render PROPERTIES ENVIRONMENT "${BUOY_TEST_ENV};ASAN_OPTIONS=detect_leaks=0")

  # The viewer under Xvfb: Release only (the solver and Mesa are too slow under the sanitizers
  # for the keys' effects to show in reasonable time).
  if(NOT BUOY_INSTRUMENTED)
    add_test(NAME cli.viewer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/viewer.sh $<TARGET_FILE:buoy_cli> ${SYSTEM_PYTHON})
    set_tests_properties(cli.viewer PROPERTIES LABELS viewer ENVIRONMENT ${BUOY_TEST_ENV}
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 600)
  endif()
  # mpirun -np 1 to 4 against one process (tests/cli/mpi_split.py): Release only (under the
  # sanitizers MPI_Init's own allocations would need suppressions).
  if(BUOY_WITH_MPI AND NOT BUOY_INSTRUMENTED)
    add_test(NAME cli.mpi_split COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_split.py
                                        $<TARGET_FILE:buoy_cli>)
    # One of the longest tests (its 2 to 4 processes share the cores with whatever runs beside
    # it): a high COST makes ctest start it first on a fresh tree, which has no timing record
    # yet, so that it does not run alone at the end. The timeout leaves room for a VM twice as
    # slow.
    set_tests_properties(cli.mpi_split PROPERTIES LABELS "cli;mpi" ENVIRONMENT ${BUOY_TEST_ENV}
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 1200 COST 1000)
    # parallel.output "per_process": .pvtu frames and checkpoints in pieces.
    add_test(NAME cli.mpi_pieces COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_pieces.py
                                         $<TARGET_FILE:buoy_cli>)
    set_tests_properties(cli.mpi_pieces PROPERTIES LABELS "cli;mpi" ENVIRONMENT ${BUOY_TEST_ENV}
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 900 COST 500)
    # The hydrostatic tank and the Archimedes ball on 2 processes (about 20 s).
    add_test(NAME validation.mpi_physics
             COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_physics.py
                     $<TARGET_FILE:buoy_cli>)
    set_tests_properties(validation.mpi_physics PROPERTIES LABELS "validation;mpi"
                         ENVIRONMENT ${BUOY_TEST_ENV} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                         TIMEOUT 900)
  endif()
  # SIGKILL at ten moments, then --resume: Release only (its moments are wall-clock times,
  # and it needs a run of some seconds).
  if(NOT BUOY_INSTRUMENTED)
    add_test(NAME cli.kill_resume COMMAND ${SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/kill_resume.py
                                          $<TARGET_FILE:buoy_cli>)
    set_tests_properties(cli.kill_resume PROPERTIES LABELS cli ENVIRONMENT ${BUOY_TEST_ENV}
                         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} TIMEOUT 300)
  endif()
endif()

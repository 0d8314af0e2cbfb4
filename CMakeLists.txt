cmake_minimum_required(VERSION 3.25)
project(buoy VERSION 0.1.0 LANGUAGES CXX)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BUOY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUOY_FUZZ "Build the scene fuzzer (clang's libFuzzer) and everything under ASan/UBSan" OFF)
# Either: the tests too slow under the sanitizers (validation, Python, the viewer) are left out.
if(BUOY_SANITIZE OR BUOY_FUZZ)
  set(BUOY_INSTRUMENTED ON)
else()
  set(BUOY_INSTRUMENTED OFF)
endif()

# The layers (src/CMakeLists.txt), each an option but the core and io: the render layer
# (EGL/OpenGL), the viewer (GLFW, Dear ImGui) and the `buoy` command (CLI11) above them.
option(BUOY_BUILD_RENDER "Build the offscreen renderer (Buoy::render: EGL, OpenGL)" ON)
option(BUOY_BUILD_VIEWER "Build the real-time viewer (Buoy::viewer: GLFW, Dear ImGui)" ON)
option(BUOY_BUILD_APP "Build the buoy command (CLI11)" ON)
option(BUOY_BUILD_PYTHON "Build the Python module buoy (pybind11, for /usr/bin/python3)" ON)
option(BUOY_BUILD_TESTS "Build the test suite" ON)
option(BUOY_BUILD_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(BUOY_WITH_MPI "Build Buoy::parallel and let buoy run over MPI processes (Open MPI, Zoltan)" ON)
if(BUOY_BUILD_VIEWER AND NOT BUOY_BUILD_RENDER)
  message(FATAL_ERROR "BUOY_BUILD_VIEWER=ON needs BUOY_BUILD_RENDER=ON (the viewer draws with the renderer)")
endif()
if(BUOY_BUILD_APP AND NOT (BUOY_BUILD_RENDER AND BUOY_BUILD_VIEWER))
  message(FATAL_ERROR "BUOY_BUILD_APP=ON needs BUOY_BUILD_RENDER=ON and BUOY_BUILD_VIEWER=ON "
                      "(buoy run --render and buoy view)")
endif()

# The core and io.
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(glm REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(tinyobjloader REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
# Rendering: OpenGL through libepoxy, offscreen through EGL, PNGs through stb; windows through
# GLFW and the panel through Dear ImGui (Debian's static library with its GLFW and OpenGL 3
# backends).
if(BUOY_BUILD_RENDER)
  pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
  pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
  pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
endif()
if(BUOY_BUILD_VIEWER)
  pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
  pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
endif()
if(BUOY_BUILD_APP)
  find_package(CLI11 REQUIRED)
endif()
if(BUOY_BUILD_PYTHON)
  # Debian's own interpreter, with numpy and pytest from Debian packages.
  if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 REQUIRED CONFIG)
endif()
if(BUOY_WITH_MPI)
  # Open MPI for the processes and their messages; Zoltan (Trilinos) for the partition. Debian's
  # ZoltanConfig.cmake names Scotch's development libraries, which Zoltan's own shared library
  # does not need: the library and its headers are found directly.
  find_package(MPI REQUIRED COMPONENTS CXX)
  find_path(ZOLTAN_INCLUDE_DIR zoltan.h PATH_SUFFIXES trilinos REQUIRED)
  find_library(ZOLTAN_LIBRARY trilinos_zoltan REQUIRED)
endif()
if(BUOY_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(BUOY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

add_compile_options(-Wall -Wextra)
# Same bits for any thread count and run: no fused multiply-add contraction differences
# between code paths, no fast-math reassociation.
add_compile_options(-ffp-contract=off)
if(BUOY_SANITIZE)
  # -O1: the SIMD code at -O0 calls a function per vector operation and runs the sanitizer
  # suite several times slower; -O1 keeps every check and the stack traces usable.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all -O1)
  add_link_options(-fsanitize=address,undefined)
  # The neighbour loops' forced inlining (BUOY_LAMBDA_INLINE) is for speed; instrumented, it
  # took the SIMD sums' compile from 3.4 to 7.5 minutes. The checks do not need it.
  add_compile_definitions(BUOY_LAMBDA_INLINE=)
endif()

if(BUOY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BUOY_FUZZ needs clang's libFuzzer: configure with CXX=clang++")
  endif()
  # -Wno-pass-failed: at -O1 clang does not vectorize, and says so at every `omp simd`.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -O1 -Wno-pass-failed)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(BUOY_LAMBDA_INLINE=)
endif()

add_subdirectory(src)
include(cmake/install.cmake)

if(BUOY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BUOY_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(BUOY_BUILD_BENCH)
  add_subdirectory(bench)
endif()

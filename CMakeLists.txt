cmake_minimum_required(VERSION 3.25)
project(buoy VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BUOY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BUOY_FUZZ "Build the scene fuzzer (clang's libFuzzer) and everything under ASan/UBSan" OFF)

find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
find_package(tinyobjloader REQUIRED)
pkg_check_modules(HWY REQUIRED IMPORTED_TARGET libhwy)
# Rendering: OpenGL through libepoxy, offscreen through EGL, windows through GLFW, the panel
# through Dear ImGui (Debian's static library with its GLFW and OpenGL 3 backends), PNGs
# through stb.
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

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
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all -O1)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(BUOY_LAMBDA_INLINE=)
endif()

file(GLOB_RECURSE BUOY_LIB_SOURCES CONFIGURE_DEPENDS src/sph/*.cpp src/boundary/*.cpp src/bodies/*.cpp
     src/scene/*.cpp src/io/*.cpp src/sim/*.cpp src/render/*.cpp src/viewer/*.cpp
     src/app/commands/*.cpp)
# The Highway files (each compiled once per SIMD target) take minutes each under the
# sanitizers, far longer than the rest: listed first, longest first, they start first and the
# other files compile beside them.
set(BUOY_SIMD_SOURCES ${PROJECT_SOURCE_DIR}/src/sph/simd/force_sums_simd.cpp
                      ${PROJECT_SOURCE_DIR}/src/sph/simd/density_sums_simd.cpp
                      ${PROJECT_SOURCE_DIR}/src/sph/simd/dfsph_sums_simd.cpp)
list(REMOVE_ITEM BUOY_LIB_SOURCES ${BUOY_SIMD_SOURCES})
add_library(buoy STATIC ${BUOY_SIMD_SOURCES} ${BUOY_LIB_SOURCES})
target_include_directories(buoy PUBLIC src)
target_link_libraries(buoy PUBLIC OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json CLI11::CLI11
                      PRIVATE PkgConfig::BULLET tinyobjloader::tinyobjloader PkgConfig::HWY
                      PkgConfig::EPOXY PkgConfig::EGL PkgConfig::GLFW PkgConfig::IMGUI PkgConfig::STB)
# SIMD targets compiled (and chosen among at run time): AVX-512, AVX2, SSE4 and the portable
# fallback. SSSE3 and AVX3_DL add compile time and nothing for these float loops.
target_compile_definitions(buoy PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")

add_executable(buoy_cli src/app/main.cpp)
set_target_properties(buoy_cli PROPERTIES OUTPUT_NAME buoy)
target_link_libraries(buoy_cli PRIVATE buoy)
target_compile_definitions(buoy_cli PRIVATE BUOY_VERSION="${PROJECT_VERSION}")

if(BUOY_FUZZ)
  foreach(fuzzer scene world mesh)
    add_executable(buoy_${fuzzer}_fuzzer tests/fuzz/${fuzzer}_fuzzer.cpp)
    target_link_libraries(buoy_${fuzzer}_fuzzer PRIVATE buoy)
    target_link_options(buoy_${fuzzer}_fuzzer PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)

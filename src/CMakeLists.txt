# Buoy's layers, each a library that links only what it needs; a layer includes the headers
# of the layers below it and never one above (tests/layers/check_layers.py checks it):
#   Buoy::core    base, scene, sph (with sph/simd), boundary, bodies, sim, api: the solver,
#                 the scene definition and loader, and the public World (include/buoy/); Highway, Bullet, glm, OpenMP, nlohmann-json,
#                 tinyobjloader, and nothing of GL, windows or the command line
#   Buoy::io      io: VTK frames, CSVs, checkpoints
#   Buoy::parallel  parallel: a world split over MPI processes (Open MPI, Zoltan)
#   Buoy::render  render: EGL/OpenGL offscreen drawing, PNG and MP4 output
#   Buoy::viewer  viewer: the GLFW window and the Dear ImGui panel
#   buoy          app: the command (CLI11)

# The Highway files (each compiled once per SIMD target) take minutes each under the
# sanitizers, far longer than the rest: listed first, longest first, they start first and the
# other files compile beside them.
set(BUOY_SIMD_SOURCES sph/simd/force_sums_simd.cpp sph/simd/density_sums_simd.cpp
                      sph/simd/dfsph_sums_simd.cpp sph/simd/surface_sums_simd.cpp)
file(GLOB BUOY_CORE_SOURCES CONFIGURE_DEPENDS base/*.cpp scene/*.cpp sph/*.cpp sph/simd/*.cpp
     boundary/*.cpp bodies/*.cpp sim/*.cpp api/*.cpp)
list(TRANSFORM BUOY_SIMD_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
list(REMOVE_ITEM BUOY_CORE_SOURCES ${BUOY_SIMD_SOURCES})
add_library(buoy_core STATIC ${BUOY_SIMD_SOURCES} ${BUOY_CORE_SOURCES})
add_library(Buoy::core ALIAS buoy_core)
set_target_properties(buoy_core PROPERTIES EXPORT_NAME core)
# The public API (include/buoy/, installed) and, in the build tree only, the internal headers
# the layers above and the tests use.
configure_file(${PROJECT_SOURCE_DIR}/include/buoy/version.hpp.in
               ${PROJECT_BINARY_DIR}/include/buoy/version.hpp @ONLY)
target_include_directories(buoy_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                            $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                            $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(buoy_core PUBLIC OpenMP::OpenMP_CXX glm::glm
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::BULLET
                      tinyobjloader::tinyobjloader PkgConfig::HWY)
# SIMD targets compiled (and chosen among at run time): AVX-512, AVX2, SSE4 and the portable
# fallback. SSSE3 and AVX3_DL add compile time and nothing for these float loops.
target_compile_definitions(buoy_core PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")

file(GLOB BUOY_IO_SOURCES CONFIGURE_DEPENDS io/*.cpp)
add_library(buoy_io STATIC ${BUOY_IO_SOURCES})
add_library(Buoy::io ALIAS buoy_io)
set_target_properties(buoy_io PROPERTIES EXPORT_NAME io)
target_link_libraries(buoy_io PUBLIC buoy_core)

if(BUOY_WITH_MPI)
  file(GLOB BUOY_PARALLEL_SOURCES CONFIGURE_DEPENDS parallel/*.cpp)
  add_library(buoy_parallel STATIC ${BUOY_PARALLEL_SOURCES})
  add_library(Buoy::parallel ALIAS buoy_parallel)
  set_target_properties(buoy_parallel PROPERTIES EXPORT_NAME parallel)
  target_include_directories(buoy_parallel SYSTEM PRIVATE ${ZOLTAN_INCLUDE_DIR})
  target_link_libraries(buoy_parallel PUBLIC buoy_core MPI::MPI_CXX PRIVATE ${ZOLTAN_LIBRARY})
endif()

if(BUOY_BUILD_RENDER)
  file(GLOB BUOY_RENDER_SOURCES CONFIGURE_DEPENDS render/*.cpp render/shaders/*.cpp)
  add_library(buoy_render STATIC ${BUOY_RENDER_SOURCES})
  add_library(Buoy::render ALIAS buoy_render)
  target_link_libraries(buoy_render PUBLIC buoy_io PRIVATE PkgConfig::EPOXY PkgConfig::EGL
                        PkgConfig::STB)
endif()

if(BUOY_BUILD_VIEWER)
  file(GLOB BUOY_VIEWER_SOURCES CONFIGURE_DEPENDS viewer/*.cpp)
  add_library(buoy_viewer STATIC ${BUOY_VIEWER_SOURCES})
  add_library(Buoy::viewer ALIAS buoy_viewer)
  target_link_libraries(buoy_viewer PUBLIC buoy_render
                        PRIVATE nlohmann_json::nlohmann_json PkgConfig::EPOXY PkgConfig::GLFW
                        PkgConfig::IMGUI)
endif()

if(BUOY_BUILD_APP)
  file(GLOB BUOY_APP_SOURCES CONFIGURE_DEPENDS app/main.cpp app/commands/*.cpp)
  add_executable(buoy_cli ${BUOY_APP_SOURCES})
  set_target_properties(buoy_cli PROPERTIES OUTPUT_NAME buoy RUNTIME_OUTPUT_DIRECTORY
                                                             ${PROJECT_BINARY_DIR})
  target_link_libraries(buoy_cli PRIVATE buoy_viewer nlohmann_json::nlohmann_json CLI11::CLI11
                        PkgConfig::HWY)
  target_compile_definitions(buoy_cli PRIVATE BUOY_VERSION="${PROJECT_VERSION}"
                             "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")
  if(BUOY_WITH_MPI)
    target_link_libraries(buoy_cli PRIVATE buoy_parallel)
    target_compile_definitions(buoy_cli PRIVATE BUOY_WITH_MPI=1)
  endif()
endif()

if(BUOY_BUILD_PYTHON)
  add_subdirectory(python)
endif()

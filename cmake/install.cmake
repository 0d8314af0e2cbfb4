# cmake --install: the public headers, Buoy::core and Buoy::io (and Buoy::parallel with MPI)
# with a CMake package (find_package(Buoy)) and pkg-config files (buoy.pc, core and io;
# buoy-parallel.pc with MPI), and the buoy command when it is built.
include(CMakePackageConfigHelpers)

set(BUOY_INSTALLED_LIBRARIES buoy_core buoy_io)
if(BUOY_WITH_MPI)
  list(APPEND BUOY_INSTALLED_LIBRARIES buoy_parallel)
endif()
install(TARGETS ${BUOY_INSTALLED_LIBRARIES} EXPORT BuoyTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# buoy/parallel.hpp only with Buoy::parallel.
if(BUOY_WITH_MPI)
  set(BUOY_LEFT_OUT_HEADER "no header left out")
else()
  set(BUOY_LEFT_OUT_HEADER "parallel.hpp")
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/buoy DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "${BUOY_LEFT_OUT_HEADER}" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/include/buoy/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/buoy)

set(BUOY_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Buoy)
install(EXPORT BuoyTargets NAMESPACE Buoy:: DESTINATION ${BUOY_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/BuoyConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/BuoyConfig.cmake
                              INSTALL_DESTINATION ${BUOY_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/BuoyConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/BuoyConfig.cmake ${PROJECT_BINARY_DIR}/BuoyConfigVersion.cmake
        DESTINATION ${BUOY_CMAKE_DIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/buoy.pc.in ${PROJECT_BINARY_DIR}/buoy.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/buoy.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
if(BUOY_WITH_MPI)
  # Zoltan has no pkg-config file of its own: its library by the path the build found.
  get_filename_component(BUOY_ZOLTAN_DIR ${ZOLTAN_LIBRARY} DIRECTORY)
  set(BUOY_ZOLTAN_LINK "-L${BUOY_ZOLTAN_DIR} -ltrilinos_zoltan")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/buoy-parallel.pc.in
                 ${PROJECT_BINARY_DIR}/buoy-parallel.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/buoy-parallel.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()

if(BUOY_BUILD_APP)
  install(TARGETS buoy_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

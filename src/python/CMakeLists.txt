# The Python module `buoy` (buoy_module.cpp) over Buoy::io, with its type stubs, in
# build/python (PYTHONPATH=build/python) and installed where Debian's python3 finds it.
# The core and io go into the module: position-independent code, and no semantic
# interposition, so that -fPIC costs the static libraries no inlining.
set_target_properties(buoy_core buoy_io PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(buoy_core PRIVATE -fno-semantic-interposition)
target_compile_options(buoy_io PRIVATE -fno-semantic-interposition)

pybind11_add_module(buoy_python NO_EXTRAS buoy_module.cpp)
set_target_properties(buoy_python PROPERTIES OUTPUT_NAME buoy
                                             LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(buoy_python PRIVATE buoy_io)
configure_file(buoy.pyi ${PROJECT_BINARY_DIR}/python/buoy.pyi COPYONLY)

# Where /usr/bin/python3 looks: /usr/lib/python3/dist-packages under /usr, else
# lib/python3.X/dist-packages under the prefix (/usr/local/lib/python3.11/dist-packages).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(BUOY_PYTHON_DIR_DEFAULT lib/python3/dist-packages)
else()
  set(BUOY_PYTHON_DIR_DEFAULT
      lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
endif()
set(BUOY_PYTHON_INSTALL_DIR ${BUOY_PYTHON_DIR_DEFAULT} CACHE STRING
    "Where cmake --install puts the Python module, under the prefix")
install(TARGETS buoy_python LIBRARY DESTINATION ${BUOY_PYTHON_INSTALL_DIR})
install(FILES buoy.pyi DESTINATION ${BUOY_PYTHON_INSTALL_DIR})

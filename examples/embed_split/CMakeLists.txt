# A program that runs one scene split over MPI processes with Buoy::parallel, built against
# the installed package (Buoy built with MPI):
#   cmake -S examples/embed_split -B build-split -DCMAKE_PREFIX_PATH=<Buoy's install prefix>
#   cmake --build build-split && mpirun -np 2 build-split/embed_split tests/scenes/split_dam.json
cmake_minimum_required(VERSION 3.25)
project(embed_split LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Buoy 0.1 REQUIRED)
add_executable(embed_split main.cpp)
target_link_libraries(embed_split PRIVATE Buoy::parallel)

# A program that embeds Buoy's core: built against the installed package,
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<Buoy's install prefix>
#   cmake --build build-embed && build-embed/embed_buoy scenes/ball_drop.json 0.5
# It links Buoy::io (and so Buoy::core): no GL, window or command-line library.
cmake_minimum_required(VERSION 3.25)
project(embed_buoy LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(Buoy 0.1 REQUIRED)
add_executable(embed_buoy main.cpp)
target_link_libraries(embed_buoy PRIVATE Buoy::io)

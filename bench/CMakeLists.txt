# Google Benchmark microbenchmarks of the hot stages (the whole-step figures come from
# `buoy run` / `buoy bench` on the scenes in bench/scenes).
add_executable(buoy_microbench microbench.cpp)
target_link_libraries(buoy_microbench PRIVATE Buoy::core benchmark::benchmark)

# Google Benchmark microbenchmarks of the hot stages (the whole-step figures come from
# `buoy run` / `buoy bench` on the scenes in bench/scenes).
add_executable(buoy_microbench microbench.cpp)
target_link_libraries(buoy_microbench PRIVATE Buoy::core benchmark::benchmark)

# Ping-pong latency and bandwidth between two MPI processes (docs/parallel.md, the cost model).
if(BUOY_WITH_MPI)
  add_executable(buoy_mpi_pingpong mpi_pingpong.cpp)
  target_link_libraries(buoy_mpi_pingpong PRIVATE MPI::MPI_CXX)
endif()

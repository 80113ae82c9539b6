# One DDS hop, shipland's endpoints against bare Fast DDS. `shipland bench` starts it, so it is
# built with or without SHIPLAND_BUILD_BENCHMARKS.
add_executable(shipland_pingpong pingpong.cpp)
target_link_libraries(shipland_pingpong PRIVATE shipland_dds shipland_security CLI11::CLI11)
add_dependencies(shipland shipland_pingpong)

# `cmake --build build --target bench-distributed`: `shipland bench` on the paper's scenario
# (the four-process figures; about five minutes), table on stdout, JSON in the build tree.
add_custom_target(bench-distributed
  COMMAND shipland bench ${PROJECT_SOURCE_DIR}/configs/paper.yaml
          --out ${CMAKE_BINARY_DIR}/bench-distributed
  DEPENDS shipland
  USES_TERMINAL)

if(NOT SHIPLAND_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

add_executable(shipland_bench_core bench_core.cpp)
target_link_libraries(shipland_bench_core PRIVATE shipland_config shipland_sim benchmark::benchmark)
target_compile_definitions(shipland_bench_core PRIVATE
  SHIPLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `cmake --build build --target bench` prints the figures (not part of the tests: timings
# belong in benchmarks).
add_custom_target(bench
  COMMAND shipland_bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_speed.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_BINARY_DIR}/bench
  DEPENDS shipland_bench_core shipland
  USES_TERMINAL)

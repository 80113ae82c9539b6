# Watching a running system from outside: ComponentStatus of every component, and the rate and
# latency of every per-step topic, as snapshots for the monitor's table and JSON.
find_package(prometheus-cpp REQUIRED)
add_library(shipland_monitor src/monitor.cpp src/format.cpp src/metrics.cpp src/run_figures.cpp)
target_include_directories(shipland_monitor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_monitor PUBLIC shipland_dds nlohmann_json::nlohmann_json
                                       PRIVATE prometheus-cpp::pull)

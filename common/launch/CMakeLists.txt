# Launching a run: the plan (what to start where, pure), the supervisor that carries it out on
# this host, child processes, this host's Fast DDS profiles, progress on stderr.
add_library(shipland_launch src/plan.cpp src/supervisor.cpp src/supervisor_start.cpp
                            src/supervisor_faults.cpp src/supervisor_checks.cpp
                            src/fault_clock.cpp src/liveness.cpp
                            src/process.cpp
                            src/deploy_profiles.cpp src/progress.cpp)
target_include_directories(shipland_launch PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_launch PUBLIC shipland_config shipland_monitor shipland_dds shipland_security
                                      PRIVATE tinyxml2 spdlog::spdlog)

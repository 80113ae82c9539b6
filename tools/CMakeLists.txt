add_executable(shipland shipland/main.cpp shipland/cmd_sim.cpp shipland/cmd_plot.cpp
                        shipland/cmd_record.cpp shipland/cmd_launch.cpp shipland/cmd_compare.cpp shipland/cmd_monitor.cpp shipland/cmd_bench.cpp shipland/bench_table.cpp shipland/bench_util.cpp
                        shipland/cmd_topology.cpp shipland/cmd_inject.cpp shipland/cmd_security.cpp
                        shipland/cmd_sweep.cpp)
target_link_libraries(shipland PRIVATE shipland_config shipland_io shipland_sim shipland_recording shipland_vessels
                                       shipland_dds shipland_monitor shipland_launch shipland_resources shipland_security CLI11::CLI11 yaml-cpp
                                       spdlog::spdlog)
target_compile_definitions(shipland PRIVATE SHIPLAND_VERSION="${PROJECT_VERSION}")
# launch starts the component executables from the directory of shipland itself.
add_dependencies(shipland vessel_motion quadrotor_plant disturbance_observer landing_controller)

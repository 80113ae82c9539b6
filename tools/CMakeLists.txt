add_executable(shipland shipland/main.cpp shipland/cmd_sim.cpp shipland/cmd_plot.cpp
                        shipland/progress.cpp)
target_link_libraries(shipland PRIVATE shipland_config shipland_io shipland_sim CLI11::CLI11
                                       spdlog::spdlog)
target_compile_definitions(shipland PRIVATE
  SHIPLAND_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot/plot_run.py"
  SHIPLAND_VERSION="${PROJECT_VERSION}")

# The four component processes. Each is a short main over the runtime below.
add_library(shipland_component runtime/src/component.cpp)
target_include_directories(shipland_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runtime/include)
target_link_libraries(shipland_component PUBLIC shipland_dds shipland_config shipland_sim
                                                CLI11::CLI11 spdlog::spdlog)

foreach(name vessel_motion quadrotor_plant disturbance_observer landing_controller)
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE shipland_component)
endforeach()
# The ship side replays recordings and CSV motion logs.
target_link_libraries(vessel_motion PRIVATE shipland_recording)

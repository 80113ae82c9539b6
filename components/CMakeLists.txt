# The four component processes. The runtime binds a role to DDS (or to a loopback bus, in
# tests); each role's binding is in <role>/binding.cpp; each main hands its
# command line to the runtime with that binding.
add_library(shipland_component runtime/src/component.cpp runtime/src/loops.cpp
                               runtime/src/process_main.cpp runtime/src/realtime.cpp
                               runtime/src/state_transfer.cpp runtime/src/run.cpp
                               runtime/src/ports.cpp runtime/src/status_board.cpp
                               runtime/src/replay_options.cpp
                               vessel_motion/binding.cpp quadrotor_plant/binding.cpp
                               disturbance_observer/binding.cpp landing_controller/binding.cpp)
target_include_directories(shipland_component PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/runtime/include)
target_link_libraries(shipland_component PUBLIC shipland_dds shipland_config shipland_sim
                                                shipland_recording shipland_vessels CLI11::CLI11
                                                spdlog::spdlog
                                         PRIVATE shipland_security)
target_compile_definitions(shipland_component PRIVATE SHIPLAND_VERSION_STRING="${PROJECT_VERSION}")

foreach(name vessel_motion quadrotor_plant disturbance_observer landing_controller)
  add_executable(${name} ${name}/main.cpp)
  target_link_libraries(${name} PRIVATE shipland_component)
endforeach()

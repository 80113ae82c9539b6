# Every vessel source in one place, each implementing the vessel stream of sim/role.hpp.
#
# shipland_motion: a recorded motion stream (CSV motion logs, validated, with derived rates where
# absent) and its playback between samples. Pure: the standard library alone.
add_library(shipland_motion src/motion_stream.cpp src/motion_csv.cpp src/motion_player.cpp)
target_include_directories(shipland_motion PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(shipland_motion PROPERTIES POSITION_INDEPENDENT_CODE ON)

# shipland_vessels: the sources a scenario's vessel.source names (a CSV log, a shipland
# recording, an MCAP file or ROS 2 bag, a live ROS 2 topic) behind one OpenVesselSource.
add_library(shipland_vessels src/vessel_replay.cpp src/mcap_vessel.cpp src/live_vessel.cpp
                             src/vessel_source.cpp)
target_include_directories(shipland_vessels PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_vessels PUBLIC shipland_motion shipland_recording shipland_mcap
                                              shipland_sim shipland_config shipland_dds
                                       PRIVATE shipland_idl_ros2 spdlog::spdlog)

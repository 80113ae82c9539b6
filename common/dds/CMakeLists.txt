# DDS glue: participants from XML QoS profiles, typed writers and readers, latest-value
# mailboxes, listener counters, IDL <-> core conversions, Fast DDS log into spdlog.
add_library(shipland_dds src/participant.cpp src/fields.cpp src/conversions.cpp src/clock.cpp src/fastdds_log.cpp
                        src/transport.cpp src/teardown.cpp src/status_reporter.cpp)
target_include_directories(shipland_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_dds PUBLIC shipland_idl shipland_core shipland_sim fastrtps spdlog::spdlog
                                   PRIVATE shipland_resources)

# Scenario files: YAML into the plain structs of the core and the simulator, with validation.
add_library(shipland_config src/scenario_config.cpp src/vessel_sections.cpp src/landing_sections.cpp
                           src/failsafe.cpp src/realtime.cpp src/standby.cpp src/yaml_reader.cpp
                           src/deployment.cpp src/air_sections.cpp)
target_include_directories(shipland_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(shipland_config PUBLIC shipland_sim PRIVATE yaml-cpp)
set_target_properties(shipland_config PROPERTIES POSITION_INDEPENDENT_CODE ON)

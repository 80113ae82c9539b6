# The single-process simulator: the core objects composed exactly as the distributed system
# composes them. Pure like the core (Eigen alone).
add_library(shipland_sim src/failsafe.cpp src/role.cpp src/vessel_role.cpp src/plant_role.cpp
                         src/observer_role.cpp src/role_state.cpp src/controller_role.cpp
                         src/simulator.cpp src/summary.cpp src/topology.cpp src/landing.cpp
                         src/over_deck.cpp src/outcome.cpp src/deck_window.cpp src/role_params.cpp
                         src/air_deck.cpp)
target_include_directories(shipland_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_sim PUBLIC shipland_core)
set_target_properties(shipland_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)

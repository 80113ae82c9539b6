# Recorded vessel motion: CSV motion logs (validated, with derived rates where absent) and
# playback between samples. Pure: the standard library alone.
add_library(shipland_replay src/motion_csv.cpp src/motion_player.cpp)
target_include_directories(shipland_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(shipland_replay PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Files of a run: trajectory.csv and summary.json, written and read back.
add_library(shipland_io src/trajectory_csv.cpp src/summary_json.cpp src/csv_table.cpp)
target_include_directories(shipland_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_io PUBLIC shipland_sim nlohmann_json::nlohmann_json PRIVATE fmt::fmt Threads::Threads)

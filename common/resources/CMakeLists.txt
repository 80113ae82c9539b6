# Where the data files are (installed beside the executable, or the source tree) and which
# Fast DDS the process runs on.
add_library(shipland_resources src/resources.cpp)
target_include_directories(shipland_resources PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_resources PUBLIC fastrtps)
target_compile_definitions(shipland_resources PRIVATE SHIPLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

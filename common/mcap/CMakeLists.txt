# MCAP, the container Foxglove, Lichtblick, PlotJuggler and `ros2 bag` open: written and read by
# shipland's own code, with no dependency on the rest of shipland (zstd and lz4 chunks: Debian's
# libzstd-dev, liblz4-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(shipland_mcap src/mcap.cpp src/mcap_reader.cpp)
target_include_directories(shipland_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_mcap PUBLIC fmt::fmt PRIVATE PkgConfig::ZSTD PkgConfig::LZ4)
set_target_properties(shipland_mcap PROPERTIES POSITION_INDEPENDENT_CODE ON)

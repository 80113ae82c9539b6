# Recordings: every sample of every shipland topic in one SQLite file that explains itself
# (type names and the IDL text stored alongside), and their export to CSV.
find_package(SQLite3 REQUIRED)

file(READ ${PROJECT_SOURCE_DIR}/idl/ShiplandTypes.idl SHIPLAND_IDL_TEXT)
configure_file(src/idl_text.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${PROJECT_SOURCE_DIR}/idl/ShiplandTypes.idl)

add_library(shipland_recording src/codecs.cpp src/schema.cpp src/database.cpp src/store.cpp
                               src/recorder.cpp src/export.cpp src/reader_coverage.cpp
                               src/reader.cpp src/fault_report.cpp src/failovers.cpp
                               src/mcap_run.cpp src/mcap_export.cpp
                               ${CMAKE_CURRENT_BINARY_DIR}/idl_text.cpp)
target_include_directories(shipland_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_definitions(shipland_recording PRIVATE SHIPLAND_VERSION_STRING="${PROJECT_VERSION}")
target_link_libraries(shipland_recording PUBLIC shipland_dds shipland_config shipland_io
                                                shipland_sim SQLite::SQLite3 spdlog::spdlog
                                                nlohmann_json::nlohmann_json shipland_mcap)

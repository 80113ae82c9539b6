# DDS Security: the credentials (two CAs, per-process identities and permissions from the
# topology, governance), their checks before a participant joins, Fast DDS's properties.
find_package(OpenSSL 3 REQUIRED)
add_library(shipland_security src/documents.cpp src/store.cpp src/issuing.cpp src/verification.cpp
                              src/pki.cpp src/enable.cpp)
target_include_directories(shipland_security PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_security PUBLIC shipland_sim shipland_dds
                                        PRIVATE OpenSSL::Crypto yaml-cpp spdlog::spdlog)

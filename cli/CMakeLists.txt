file(GLOB AVIS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(avis ${AVIS_CLI_SOURCES})
target_link_libraries(avis PRIVATE avis_api avis_scaleout CLI11::CLI11)
# `avis bench --peers`: the benchmark peers, when they were built (-DAVIS_BENCH_PEERS=ON).
if(AVIS_PEERS_BUILT)
  target_link_libraries(avis PRIVATE avis_peers)
  target_compile_definitions(avis PRIVATE AVIS_HAVE_PEERS)
endif()

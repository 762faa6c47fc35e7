# avis_peers: the benchmarks' peers, Embree 3 and Mesa llvmpipe through OSMesa. Configured by the
# top-level CMakeLists.txt (AVIS_BENCH_PEERS) only when at least one of them was found; a peer not
# found compiles to stubs that say it was not built.
add_library(avis_peers STATIC peers.cpp missing.cpp)
target_include_directories(avis_peers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(avis_peers PUBLIC avis_core)
if(AVIS_PEER_EMBREE)
  target_sources(avis_peers PRIVATE embree_peer.cpp)
  target_compile_definitions(avis_peers PRIVATE AVIS_PEER_EMBREE)
  target_link_libraries(avis_peers PRIVATE embree TBB::tbb)
endif()
if(AVIS_PEER_GL)
  target_sources(avis_peers PRIVATE gl_peer.cpp)
  target_compile_definitions(avis_peers PRIVATE AVIS_PEER_GL)
  target_link_libraries(avis_peers PRIVATE PkgConfig::OSMESA)
endif()

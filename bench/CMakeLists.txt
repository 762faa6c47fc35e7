# Benchmark programs: each prints JSON with the machine and build it ran on (machine.hpp).
add_executable(zbuffer_bench zbuffer_bench.cpp)
target_link_libraries(zbuffer_bench PRIVATE avis_core)

add_executable(bsp_bench bsp_bench.cpp)
target_link_libraries(bsp_bench PRIVATE avis_bsp avis_core)

add_executable(scanline_bench scanline_bench.cpp)
target_link_libraries(scanline_bench PRIVATE avis_scanline avis_bsp avis_core)

add_executable(exact_bench exact_bench.cpp)
target_link_libraries(exact_bench PRIVATE avis_bsp avis_core)

add_executable(texture_bench texture_bench.cpp)
target_link_libraries(texture_bench PRIVATE avis_core)

add_executable(shadow_bench shadow_bench.cpp)
target_link_libraries(shadow_bench PRIVATE avis_shadowvol avis_bsp avis_scanline avis_warnock avis_core)

# peers_bench: avis against Embree and llvmpipe on one scene and camera (bench/peers).
if(AVIS_PEERS_BUILT)
  add_executable(peers_bench peers_bench.cpp)
  target_link_libraries(peers_bench PRIVATE avis_peers avis_bsp avis_core)
endif()

add_executable(draw_bench draw_bench.cpp)
target_link_libraries(draw_bench PRIVATE avis_core)

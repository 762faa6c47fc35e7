# Benchmark programs: each prints JSON with the machine and build it ran on (machine.hpp).

add_executable(zbuffer_bench zbuffer_bench.cpp)
target_link_libraries(zbuffer_bench PRIVATE avis_core)

if(TARGET avis_bsp)
  add_executable(bsp_bench bsp_bench.cpp)
  target_link_libraries(bsp_bench PRIVATE avis_bsp avis_core)
endif()

if(TARGET avis_scanline)
  add_executable(scanline_bench scanline_bench.cpp)
  target_link_libraries(scanline_bench PRIVATE avis_scanline avis_core)
  if(TARGET avis_bsp)
    target_link_libraries(scanline_bench PRIVATE avis_bsp)
    target_compile_definitions(scanline_bench PRIVATE AVIS_HAVE_BSP=1)
  endif()
endif()

add_executable(exact_bench exact_bench.cpp)
target_link_libraries(exact_bench PRIVATE avis_core)
if(TARGET avis_bsp)
  target_link_libraries(exact_bench PRIVATE avis_bsp)
  target_compile_definitions(exact_bench PRIVATE AVIS_HAVE_BSP=1)
endif()

# libFuzzer targets (-DAVIS_FUZZ=ON, clang only): the mesh and scene readers and the whole render of
# tiny scenes. The whole build is compiled with -fsanitize=fuzzer-no-link,address,undefined (root
# CMakeLists.txt); the targets link libFuzzer's main. scripts/fuzz.sh builds and runs them.
foreach(t off obj ply stl scene render)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE avis_bsp avis_scanline avis_warnock avis_core)
  target_include_directories(fuzz_${t} PRIVATE ${CMAKE_SOURCE_DIR})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()

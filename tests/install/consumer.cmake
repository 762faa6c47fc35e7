# The installed package, as a user gets it (ctest: install:consumer). Run with cmake -P:
#   -DBUILD_DIR=<avis build> -DSOURCE_DIR=<avis source> -DWORK_DIR=<scratch> -DCXX_FLAGS=<flags>
# 1. cmake --install BUILD_DIR into WORK_DIR/prefix, and checks the tree: the binary, the libraries,
#    the package files, public headers only;
# 2. configures and builds examples/consumer against that prefix alone (find_package(avis CONFIG));
# 3. runs it on a small mesh written here and compares its output, byte for byte, with
#    `avis render MESH --aa exact --areas` of the installed binary.
cmake_minimum_required(VERSION 3.22)
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "consumer.cmake: -D${v}=... is required")
  endif()
endforeach()

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

foreach(f bin/avis include/avis/core/io/io.hpp include/avis/core/exact/visible_map.hpp include/avis/bsp/tiles.hpp
          lib/cmake/avis/avisConfig.cmake lib/cmake/avis/avisConfigVersion.cmake lib/cmake/avis/avisTargets.cmake
          lib/libavis_core.a lib/libavis_bsp.a lib/libavis_scanline.a lib/libavis_shadowvol.a lib/libavis_warnock.a)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install: ${f} is missing from the installed tree")
  endif()
endforeach()
file(GLOB_RECURSE private_headers ${prefix}/include/*/internal/*)
file(GLOB_RECURSE sources ${prefix}/include/*.cpp)
if(private_headers OR sources)
  message(FATAL_ERROR "install: private headers or sources installed: ${private_headers} ${sources}")
endif()

# A cube and a triangle through it (the triangle pierces the cube's front face), a non-planar quad
# (triangulated: both pieces keep its id) and a quad hidden behind the cube.
file(WRITE ${WORK_DIR}/scene.off "OFF
16 9 0
-1 -1 -1
1 -1 -1
1 1 -1
-1 1 -1
-1 -1 1
1 -1 1
1 1 1
-1 1 1
-2 -1.5 0
2 -0.5 0.5
0 2 2.5
1.5 -2 -1
3 -2 -1.5
3 0 -1
1.5 0.2 -1
0 0 -3
4 0 3 2 1
4 4 5 6 7
4 0 1 5 4
4 2 3 7 6
4 1 2 6 5
4 0 4 7 3
3 8 9 10
4 11 12 13 14
3 15 15 15
")

run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${WORK_DIR}/consumer
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer -j2)
run("the consumer" ${WORK_DIR}/consumer/visible_area ${WORK_DIR}/scene.off 64x48)
set(consumer_csv "${run_output}")
run("avis render --areas" ${prefix}/bin/avis render ${WORK_DIR}/scene.off --size 64x48 --aa exact -q
    -o ${WORK_DIR}/scene.png --areas ${WORK_DIR}/cli.csv)
file(READ ${WORK_DIR}/cli.csv cli_csv)

string(REGEX MATCHALL "\n[0-9]+," ids "${cli_csv}")
list(LENGTH ids n)
if(NOT n EQUAL 9)
  message(FATAL_ERROR "avis render --areas: expected 9 facet ids, got ${n}:\n${cli_csv}")
endif()
if(NOT consumer_csv STREQUAL cli_csv)
  message(FATAL_ERROR "the consumer's areas differ from the CLI's:\nconsumer:\n${consumer_csv}\navis:\n${cli_csv}")
endif()
message(STATUS "consumer and avis render --areas agree:\n${consumer_csv}")

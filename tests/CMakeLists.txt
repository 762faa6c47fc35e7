# One Catch2 executable per tests/test_*.cpp, sharing one compiled main; ctest discovers the
# test cases. Every executable links all the libraries that exist.
include(Catch)
add_library(avis_catch_main OBJECT catch_main.cpp)
target_link_libraries(avis_catch_main PUBLIC Catch2::Catch2)

set(AVIS_LIBS avis_core)
set(AVIS_HAVE)
foreach(algo bsp scanline shadowvol)
  if(TARGET avis_${algo})
    list(APPEND AVIS_LIBS avis_${algo})
    string(TOUPPER ${algo} ALGO)
    list(APPEND AVIS_HAVE AVIS_HAVE_${ALGO}=1)
  endif()
endforeach()

file(GLOB AVIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${AVIS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:avis_catch_main>)
  target_link_libraries(${name} PRIVATE ${AVIS_LIBS} Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE AVIS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             AVIS_BINARY="$<TARGET_FILE:avis>" ${AVIS_HAVE})
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 300)
endforeach()

# Everything ctest runs, as one target: every test executable and the avis binary the CLI tests
# call (scripts/sanitize.sh builds this; several --target goals would be built one at a time).
add_custom_target(avis_test_suite)
add_dependencies(avis_test_suite avis)
foreach(src ${AVIS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(avis_test_suite ${name})
endforeach()

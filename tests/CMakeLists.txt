# One Catch2 executable per test_*.cpp (tests/<folder>/ mirrors the sources they test), sharing
# one compiled main and the test support library (the exact occlusion oracle and the rational
# visibility oracle, compiled once); ctest discovers the test cases.
include(Catch)
add_library(avis_catch_main OBJECT catch_main.cpp)
target_link_libraries(avis_catch_main PUBLIC Catch2::Catch2)

add_library(avis_test_support STATIC occlusion_oracle.cpp oracle.cpp)
target_include_directories(avis_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(avis_test_support PUBLIC avis_bsp avis_scanline avis_shadowvol avis_warnock avis_core)

file(GLOB_RECURSE AVIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# tests/bench/: the benchmark peers, only in a build that has them (-DAVIS_BENCH_PEERS=ON).
if(NOT AVIS_PEERS_BUILT)
  list(FILTER AVIS_TESTS EXCLUDE REGEX "/tests/bench/")
endif()
# tests/exr/: the EXR output read back with the OpenEXR library, in a build that writes EXR.
if(NOT AVIS_EXR_BUILT)
  list(FILTER AVIS_TESTS EXCLUDE REGEX "/tests/exr/")
endif()
foreach(src ${AVIS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src} $<TARGET_OBJECTS:avis_catch_main>)
  target_link_libraries(${name} PRIVATE avis_test_support Catch2::Catch2)
  if(src MATCHES "/tests/bench/")
    target_link_libraries(${name} PRIVATE avis_peers)
  endif()
  if(src MATCHES "/tests/exr/")
    target_link_libraries(${name} PRIVATE OpenEXR::OpenEXR)
  endif()
  target_compile_definitions(${name} PRIVATE AVIS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             AVIS_BINARY="$<TARGET_FILE:avis>")
  # The scale-out tests run the binary under mpirun when the build has MPI.
  if(AVIS_MPI_BUILT AND AVIS_MPIEXEC)
    target_compile_definitions(${name} PRIVATE AVIS_MPIEXEC="${AVIS_MPIEXEC}")
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 300)
  # Catch2 v2's discovery takes an executable that dies before main (a sanitizer report in a
  # static initializer, exit code 1) for one with a single test and then registers none: this
  # test fails instead when the executable cannot list its test cases cleanly.
  add_test(NAME ${name}:lists_its_test_cases COMMAND ${name} --list-test-names-only)
  set_tests_properties(${name}:lists_its_test_cases PROPERTIES PASS_REGULAR_EXPRESSION "[A-Za-z]"
                       FAIL_REGULAR_EXPRESSION "Sanitizer|runtime error|ERROR" TIMEOUT 60)
endforeach()

# Everything ctest runs, as one target: every test executable and the avis binary the CLI tests
# call (scripts/sanitize.sh builds this; several --target goals would be built one at a time).
add_custom_target(avis_test_suite)
add_dependencies(avis_test_suite avis)
foreach(src ${AVIS_TESTS})
  get_filename_component(name ${src} NAME_WE)
  add_dependencies(avis_test_suite ${name})
endforeach()

# The installed CMake package: cmake --install into a scratch prefix, examples/consumer built against
# it and its visible areas compared with `avis render --areas` (tests/install/consumer.cmake). The
# consumer links the libraries as built, so it takes the sanitizer flags of a sanitizer build.
set(AVIS_CONSUMER_FLAGS "")
if(AVIS_SANITIZE)
  set(AVIS_CONSUMER_FLAGS "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()
add_test(NAME install:consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer "-DCXX_FLAGS=${AVIS_CONSUMER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer.cmake)
set_tests_properties(install:consumer PROPERTIES TIMEOUT 600)

# The Python module (when built): tests/python/test_avis.py against the avis binary, with
# PYTHONPATH set to the build tree's python/ (as the README says).
if(AVIS_PYTHON_BUILT)
  # Under pytest (Debian's python3-pytest, which the test set-up installs) when the interpreter has it.
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest" RESULT_VARIABLE pytest_rc OUTPUT_QUIET ERROR_QUIET)
  if(pytest_rc EQUAL 0)
    add_test(NAME python:test_avis COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                           ${CMAKE_CURRENT_SOURCE_DIR}/python/test_avis.py)
  else()
    add_test(NAME python:test_avis COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_avis.py)
  endif()
  set_tests_properties(python:test_avis PROPERTIES TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;AVIS_BINARY=$<TARGET_FILE:avis>;AVIS_README=${PROJECT_SOURCE_DIR}/README.md")
  add_dependencies(avis_test_suite _avis)
  # A sanitizer build's module needs the sanitizer runtimes loaded first (the interpreter is not
  # instrumented): they are preloaded, and leak detection is off (the interpreter keeps its objects
  # until exit by design); every other ASan and UBSan check stays on.
  if(AVIS_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE ubsan_rt OUTPUT_STRIP_TRAILING_WHITESPACE)
    set_property(TEST python:test_avis APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=${asan_rt}:${ubsan_rt}"
                 "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=0")
  endif()
endif()

cmake_minimum_required(VERSION 3.22)
project(avis VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AVIS_TESTS "Build the Catch2 test suite" ON)
option(AVIS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AVIS_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# CGAL relies on correct IEEE rounding for its interval filters: never -ffast-math.
add_compile_options(-Wall -Wextra -frounding-math)
# GCC 12 reports -Wrestrict false positives inside std::string's operator+ (GCC PR 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(AVIS_SANITIZE)
  # The vptr check stays on: CGAL's Arrangement_2 downcast (reached from the tests' exact oracle) is
  # suppressed at run time by scripts/ubsan.supp, which scripts/sanitize.sh passes in UBSAN_OPTIONS.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(AVIS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "AVIS_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything instrumented for coverage and checked by ASan + UBSan; fuzz targets add libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(CGAL REQUIRED)
# CGAL's CMake modules ship a FindOpenMesh that shadows OpenMesh's own config: ask for CONFIG.
find_package(OpenMesh CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

# Each folder is one library target; cli -> {bsp, scanline, shadowvol} -> core.
add_subdirectory(core)
add_subdirectory(bsp)
add_subdirectory(scanline)
add_subdirectory(shadowvol)
add_subdirectory(cli)
add_subdirectory(bench)
if(AVIS_FUZZ)
  add_subdirectory(fuzz)
endif()

if(AVIS_TESTS)
  find_package(Catch2 REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()

# A program using the installed avis library:
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<avis prefix> && cmake --build consumer-build
#   consumer-build/visible_area MESH [WxH]
cmake_minimum_required(VERSION 3.22)
project(avis_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(avis CONFIG REQUIRED)

add_executable(visible_area visible_area.cpp)
target_link_libraries(visible_area PRIVATE avis::avis)

# A standalone client of an installed libremesh:
#   cmake -S examples/quality_report -B /tmp/qr -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build /tmp/qr && /tmp/qr/quality_report tests/data/cube1k
cmake_minimum_required(VERSION 3.20)
project(remesh_quality_report LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(remesh 0.1 REQUIRED)

add_executable(quality_report main.cpp)
target_link_libraries(quality_report PRIVATE remesh::remesh)

# A standalone client of an installed libremesh using the dynamic step API:
#   cmake -S examples/step_api -B /tmp/step_api -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build /tmp/step_api && /tmp/step_api/step_api
cmake_minimum_required(VERSION 3.20)
project(remesh_step_api LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(remesh 0.1 REQUIRED)

add_executable(step_api main.cpp)
target_link_libraries(step_api PRIVATE remesh::remesh)

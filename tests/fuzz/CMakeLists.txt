# The fuzz targets, one per input path. Every fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput and becomes the executable fuzz_<name>:
# - with REMESH_FUZZ (clang, tools/fuzz.sh): a libFuzzer binary;
# - otherwise: linked with replay_main.cpp, and registered as the test
#   fuzz.<name>, which replays the seed corpus corpus/<name>/ and the inputs
#   of past findings, tests/data/bad/<name>/ (regression tests).
add_library(remesh_fuzz_support STATIC fuzz_support.cpp field_checks.cpp)
# The readers' in-memory entry points are internal (io/formats.hpp): the
# internal archive.
target_link_libraries(remesh_fuzz_support PUBLIC remesh_internal)

file(GLOB REMESH_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
list(REMOVE_ITEM REMESH_FUZZ_TARGETS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_support.cpp)
set(REMESH_FUZZERS)
foreach(source ${REMESH_FUZZ_TARGETS})
  get_filename_component(target ${source} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  if(name STREQUAL "scene" AND NOT TARGET elastic_sim)
    continue()
  endif()
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE remesh_fuzz_support)
  if(REMESH_FUZZ)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(${target} PRIVATE replay_main.cpp)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    # Globbed so that a new finding's directory re-runs the configuration.
    file(GLOB past_findings CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/bad/${name}/*)
    if(past_findings)
      list(APPEND inputs ${PROJECT_SOURCE_DIR}/tests/data/bad/${name})
    endif()
    add_test(NAME fuzz.${name} COMMAND ${target} ${inputs})
    set_tests_properties(fuzz.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
  endif()
  list(APPEND REMESH_FUZZERS ${target})
endforeach()

find_package(CLI11 2.0 REQUIRED CONFIG)
target_link_libraries(fuzz_specs PRIVATE CLI11::CLI11)
# The motions of `remesh deform` are the command's own code.
target_sources(fuzz_motion PRIVATE ${PROJECT_SOURCE_DIR}/tools/remesh/motion.cpp)
target_include_directories(fuzz_motion PRIVATE ${PROJECT_SOURCE_DIR}/tools/remesh)
if(TARGET fuzz_scene)
  target_link_libraries(fuzz_scene PRIVATE elastic_sim::elastic_sim)
endif()
add_custom_target(fuzzers DEPENDS ${REMESH_FUZZERS})

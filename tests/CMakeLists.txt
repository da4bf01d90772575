# Unit and integration tests (Catch2 2.13 via CTest). Each tests/<area>/test_*.cpp
# mirrors libremesh/src/<area>/.
find_package(Catch2 REQUIRED)
include(Catch)

file(GLOB_RECURSE REMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
add_executable(remesh_tests main.cpp support/test_support.cpp ${REMESH_TEST_SOURCES})
target_link_libraries(remesh_tests PRIVATE remesh::remesh Catch2::Catch2)
# Tests may exercise internal headers.
target_include_directories(remesh_tests PRIVATE ${PROJECT_SOURCE_DIR}/libremesh/src ${CMAKE_CURRENT_SOURCE_DIR})
get_filename_component(REMESH_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)
target_compile_definitions(remesh_tests PRIVATE
  REMESH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")
catch_discover_tests(remesh_tests)

# Command-line tests (exit codes, messages, no partial output).
if(TARGET remesh_cli)
  file(GLOB REMESH_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script ${REMESH_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:remesh_cli> ${CMAKE_CURRENT_SOURCE_DIR}/data)
    set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
endif()

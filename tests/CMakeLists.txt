# Unit and integration tests (Catch2 2.13 via CTest). Each tests/<area>/test_*.cpp
# mirrors libremesh/src/<area>/.
find_package(Catch2 REQUIRED)
include(Catch)

file(GLOB_RECURSE REMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
if(NOT TARGET elastic_sim)
  list(FILTER REMESH_TEST_SOURCES EXCLUDE REGEX "/sim/test_")
endif()
# tests/tools/ tests the command's own pieces (the scripted motions of deform).
add_executable(remesh_tests main.cpp support/test_support.cpp support/parallel_checks.cpp ${REMESH_TEST_SOURCES}
                            ${PROJECT_SOURCE_DIR}/tools/remesh/motion.cpp)
target_link_libraries(remesh_tests PRIVATE remesh::remesh Catch2::Catch2)
if(OpenMP_CXX_FOUND)
  # libremesh links OpenMP privately; the thread-control tests query omp_* themselves.
  target_link_libraries(remesh_tests PRIVATE OpenMP::OpenMP_CXX)
endif()
if(TARGET elastic_sim)
  # The [sim] tests drive elastic_sim through its library and its command.
  target_link_libraries(remesh_tests PRIVATE elastic_sim::elastic_sim)
  target_compile_definitions(remesh_tests PRIVATE ELASTIC_SIM_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                  ELASTIC_SIM_CLI="$<TARGET_FILE:elastic_sim_cli>")
  add_dependencies(remesh_tests elastic_sim_cli)
endif()
# Tests may exercise internal headers.
target_include_directories(remesh_tests PRIVATE ${PROJECT_SOURCE_DIR}/libremesh/src ${CMAKE_CURRENT_SOURCE_DIR}
                                                ${PROJECT_SOURCE_DIR}/tools/remesh)
get_filename_component(REMESH_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)
target_compile_definitions(remesh_tests PRIVATE
  REMESH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")
# Every test passes with 1 and with 2 threads. The discovered tests
# run with 2 (the library's parallel loops really split; results must not
# change), and the whole binary runs once more on one thread.
catch_discover_tests(remesh_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
add_test(NAME threads1.remesh_tests COMMAND remesh_tests)
set_tests_properties(threads1.remesh_tests PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 2400)

# Command-line tests (exit codes, messages, no partial output).
if(TARGET remesh_cli)
  file(GLOB REMESH_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  list(FILTER REMESH_CLI_TESTS EXCLUDE REGEX "/install_package\\.sh$")  # registered below
  foreach(script ${REMESH_CLI_TESTS})
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:remesh_cli> ${CMAKE_CURRENT_SOURCE_DIR}/data)
    set_tests_properties(cli.${name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
  endforeach()
endif()

# tests/cli/render.sh (registered above as cli.render) renders a short
# elastic-sim run: it is told where elastic-sim is, instead of a new add_test
# under a second name that would run it twice.
if(TARGET remesh_cli AND TARGET elastic_sim_cli AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/render.sh)
  set_tests_properties(cli.render PROPERTIES ENVIRONMENT "ELASTIC_SIM=$<TARGET_FILE:elastic_sim_cli>")
endif()

# The installed package: cmake --install this tree to a temporary prefix, then
# build and run examples/ against it with find_package(remesh).
add_test(NAME cli.install_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/install_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(cli.install_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

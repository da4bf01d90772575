# Unit and integration tests (Catch2 2.13 via CTest). Each tests/<area>/test_*.cpp
# mirrors libremesh/src/<area>/.
find_package(Catch2 REQUIRED)
include(Catch)

file(GLOB_RECURSE REMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
file(GLOB REMESH_SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/test_*.cpp)
list(FILTER REMESH_TEST_SOURCES EXCLUDE REGEX "/sim/test_")
# The library's tests exercise internal headers: they link the internal
# archive (the library's own objects, every symbol reachable). tests/tools/
# tests the command's own pieces (the scripted motions of deform).
add_executable(remesh_tests main.cpp support/test_support.cpp support/parallel_checks.cpp support/surface_sampling.cpp
                            ${REMESH_TEST_SOURCES}
                            ${PROJECT_SOURCE_DIR}/tools/remesh/motion.cpp)
target_link_libraries(remesh_tests PRIVATE remesh_internal Catch2::Catch2)
target_include_directories(remesh_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools/remesh)
set(REMESH_TEST_TARGETS remesh_tests)
if(TARGET elastic_sim)
  # The [sim] tests drive elastic_sim through its library and its command,
  # over the installed surface: elastic_sim and the shared libremesh.
  add_executable(remesh_sim_tests main.cpp support/test_support.cpp ${REMESH_SIM_TEST_SOURCES})
  target_link_libraries(remesh_sim_tests PRIVATE elastic_sim::elastic_sim Catch2::Catch2)
  target_include_directories(remesh_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(remesh_sim_tests PRIVATE ELASTIC_SIM_SCENE_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                      ELASTIC_SIM_CLI="$<TARGET_FILE:elastic_sim_cli>")
  add_dependencies(remesh_sim_tests elastic_sim_cli)
  list(APPEND REMESH_TEST_TARGETS remesh_sim_tests)
endif()
get_filename_component(REMESH_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)
# Every test passes with 1 and with 2 threads. The discovered tests
# run with 2 (the library's parallel loops really split; results must not
# change), and each whole binary runs once more on one thread.
foreach(target ${REMESH_TEST_TARGETS})
  if(OpenMP_CXX_FOUND)
    # libremesh links OpenMP privately; the thread-control tests query omp_* themselves.
    target_link_libraries(${target} PRIVATE OpenMP::OpenMP_CXX)
  endif()
  target_compile_definitions(${target} PRIVATE
    REMESH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")
  catch_discover_tests(${target} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
  add_test(NAME threads1.${target} COMMAND ${target})
  set_tests_properties(threads1.${target} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 2400)
endforeach()

# Command-line tests (exit codes, messages, no partial output).
if(TARGET remesh_cli)
  file(GLOB REMESH_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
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

# The Python package (REMESH_PYTHON): each tests/python/test_*.py under
# pytest, importing the build tree's package; the tests that compare with
# the command run it. No bytecode or pytest cache is written into the source tree.
if(TARGET remesh_python AND TARGET remesh_cli)
  file(GLOB REMESH_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(script ${REMESH_PYTHON_TESTS})
    get_filename_component(name ${script} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name} COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${script})
    set_tests_properties(python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT
      "PYTHONPATH=${REMESH_PYTHON_BUILD_DIR};PYTHONDONTWRITEBYTECODE=1;REMESH_CLI=$<TARGET_FILE:remesh_cli>;OMP_NUM_THREADS=2")
  endforeach()
endif()

# The shared library's symbol table is its public API (hidden visibility).
if(REMESH_SHARED)
  add_test(NAME package.exported_symbols
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/exported_symbols.sh $<TARGET_FILE:remesh>
            ${PROJECT_SOURCE_DIR}/libremesh/include)
  set_tests_properties(package.exported_symbols PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The source folders form a stack (docs/architecture.md).
add_test(NAME package.layering COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/layering.sh ${PROJECT_SOURCE_DIR}/libremesh/src)

# The installed package: cmake --install this tree to a temporary prefix, then
# build and run examples/ against it with find_package(remesh).
add_test(NAME package.install_package
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/install_package.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/data)
set_tests_properties(package.install_package PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)

# Distributed improvement on MPI (REMESH_MPI, off in sanitizer trees):
# tests/distributed, under mpirun.
if(TARGET remesh_mpi_cli)
  add_subdirectory(distributed)
endif()

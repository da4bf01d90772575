# The distributed driver's tests (REMESH_MPI), run under mpirun: the
# library tests on N = 1..4 ranks, the command on bad input, and the
# improvement of cube10k and bunny_q on N = 1..4 ranks checked against the
# single-process run. Ranks oversubscribe the cores (CI has 2), each on one
# thread; mpirun may run as root (CI does).
set(REMESH_MPI_TEST_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1")
set(data ${CMAKE_CURRENT_SOURCE_DIR}/../data)
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)

add_executable(remesh_mpi_tests mpi_tests.cpp)
target_link_libraries(remesh_mpi_tests PRIVATE remesh::remesh_mpi)
add_executable(remesh_distributed_compare compare_meshes.cpp)
target_link_libraries(remesh_distributed_compare PRIVATE remesh::remesh)

foreach(n 1 2 3 4)
  add_test(NAME distributed.library.np${n}
    COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --bind-to none -np ${n} $<TARGET_FILE:remesh_mpi_tests> ${data} ${work}/library${n})
  set_tests_properties(distributed.library.np${n} PROPERTIES TIMEOUT 300 ENVIRONMENT "${REMESH_MPI_TEST_ENV}")
  file(MAKE_DIRECTORY ${work}/library${n})
endforeach()

add_test(NAME distributed.errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/errors.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:remesh_mpi_cli> ${data} ${work}/errors)
set_tests_properties(distributed.errors PROPERTIES TIMEOUT 600 ENVIRONMENT "${REMESH_MPI_TEST_ENV}")

add_test(NAME distributed.readme_example
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/readme_example.sh ${PROJECT_SOURCE_DIR}/README.md ${MPIEXEC_EXECUTABLE}
          $<TARGET_FILE:remesh_mpi_cli> ${data} ${work}/readme)
set_tests_properties(distributed.readme_example PROPERTIES TIMEOUT 600 ENVIRONMENT "${REMESH_MPI_TEST_ENV}")

# The single-process run of each mesh once (a fixture), then N = 1..4.
# N = 1 with one round is the single-process schedule itself. bunny_q runs
# its later rounds on the bands only (--band-rounds, 2 rounds): its three
# whole rounds take ~4 minutes at N = 4 on 2 cores, beyond the suite's budget.
foreach(mesh cube10k bunny_q)
  add_test(NAME distributed.${mesh}.single
    COMMAND $<TARGET_FILE:remesh_cli> improve ${data}/${mesh}.node -o ${work}/${mesh}/single.vtu -q --threads 1)
  set_tests_properties(distributed.${mesh}.single PROPERTIES FIXTURES_SETUP single_${mesh} TIMEOUT 300)
  file(MAKE_DIRECTORY ${work}/${mesh})
  foreach(n 1 2 3 4)
    if(n EQUAL 1)
      set(extra --iterations 1)
    elseif(mesh STREQUAL "bunny_q")
      set(extra --band-rounds --iterations 2)
    else()
      set(extra)
    endif()
    add_test(NAME distributed.${mesh}.np${n}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/improve_mesh.sh ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:remesh_mpi_cli>
              $<TARGET_FILE:remesh_distributed_compare> ${n} ${data}/${mesh}.node ${work}/${mesh}/single.vtu
              ${work}/${mesh} -q ${extra})
    set_tests_properties(distributed.${mesh}.np${n} PROPERTIES FIXTURES_REQUIRED single_${mesh} TIMEOUT 900
      ENVIRONMENT "${REMESH_MPI_TEST_ENV}")
  endforeach()
endforeach()

# libremesh_mpi exports its public API only, like libremesh.
if(REMESH_SHARED)
  add_test(NAME distributed.exported_symbols
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/../package/exported_symbols.sh $<TARGET_FILE:remesh_mpi>
            ${PROJECT_SOURCE_DIR}/libremesh/include)
  set_tests_properties(distributed.exported_symbols PROPERTIES SKIP_RETURN_CODE 77)
endif()

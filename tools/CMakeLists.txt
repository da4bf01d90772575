# The remesh command: a thin CLI11 shell over the library.
file(GLOB REMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/remesh/*.cpp)
find_package(CLI11 2.0 REQUIRED CONFIG)  # Debian libcli11-dev
add_executable(remesh_cli ${REMESH_CLI_SOURCES})
set_target_properties(remesh_cli PROPERTIES OUTPUT_NAME remesh)
target_link_libraries(remesh_cli PRIVATE remesh::remesh CLI11::CLI11)
target_include_directories(remesh_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/remesh)
remesh_install_program(remesh_cli)  # -> <prefix>/bin/remesh

# remesh-mpi: the distributed driver's command (REMESH_MPI), a thin shell
# with the improvement flags of remesh improve (remesh/improve_flags.cpp).
if(TARGET remesh_mpi)
  file(GLOB REMESH_MPI_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/remesh-mpi/*.cpp)
  add_executable(remesh_mpi_cli ${REMESH_MPI_CLI_SOURCES} remesh/improve_flags.cpp remesh/cli.cpp remesh/interrupt.cpp
                 remesh/process_memory.cpp)
  set_target_properties(remesh_mpi_cli PROPERTIES OUTPUT_NAME remesh-mpi)
  target_link_libraries(remesh_mpi_cli PRIVATE remesh::remesh_mpi CLI11::CLI11)
  target_include_directories(remesh_mpi_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/remesh)
  remesh_install_program(remesh_mpi_cli)
endif()

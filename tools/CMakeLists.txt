# The remesh command: a thin CLI11 shell over the library.
file(GLOB REMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/remesh/*.cpp)
find_package(CLI11 2.0 REQUIRED CONFIG)  # Debian libcli11-dev
add_executable(remesh_cli ${REMESH_CLI_SOURCES})
set_target_properties(remesh_cli PROPERTIES OUTPUT_NAME remesh)
target_link_libraries(remesh_cli PRIVATE remesh::remesh CLI11::CLI11)
target_include_directories(remesh_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/remesh)
remesh_install_program(remesh_cli)  # -> <prefix>/bin/remesh

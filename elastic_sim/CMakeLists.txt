# elastic_sim: the bundled Lagrangian elastic FEM (backward Euler, projected
# Newton) and its scene runner. Uses only the public API of libremesh.
find_package(nlohmann_json 3 REQUIRED)

file(GLOB ELASTIC_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(elastic_sim ${ELASTIC_SIM_SOURCES})
add_library(elastic_sim::elastic_sim ALIAS elastic_sim)
target_include_directories(elastic_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(elastic_sim PUBLIC remesh::remesh Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(elastic_sim PRIVATE -Wall -Wextra -Wno-unused-parameter)
# The physics is single-threaded by design (deterministic, "one core"
# throughput): keep Eigen's OpenMP paths (sparse products inside CG) off even
# though libremesh links OpenMP.
target_compile_definitions(elastic_sim PRIVATE EIGEN_DONT_PARALLELIZE)

add_executable(elastic_sim_cli ${CMAKE_CURRENT_SOURCE_DIR}/app/main.cpp)
set_target_properties(elastic_sim_cli PROPERTIES OUTPUT_NAME elastic-sim)
find_package(CLI11 2.0 REQUIRED CONFIG)  # Debian libcli11-dev
target_link_libraries(elastic_sim_cli PRIVATE elastic_sim CLI11::CLI11)
remesh_install_program(elastic_sim_cli)  # -> <prefix>/bin/elastic-sim

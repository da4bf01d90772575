# Benchmarks (Google Benchmark). Run them with tools/bench.sh; record the
# figures in docs/performance.md.
file(GLOB REMESH_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
add_executable(remesh_bench ${REMESH_BENCH_SOURCES} bench_support.cpp)
# The micro-benchmarks time internal operations: the internal archive.
target_link_libraries(remesh_bench PRIVATE remesh_internal benchmark::benchmark benchmark::benchmark_main)
target_include_directories(remesh_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
get_filename_component(REMESH_SHARED_MESHES "${PROJECT_SOURCE_DIR}/../shared/meshes" ABSOLUTE)
target_compile_definitions(remesh_bench PRIVATE REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")

# Whole-mesh work at 1 vs N threads with the outputs compared
# (a plain program: it times and checks, Google Benchmark cannot compare outputs).
add_executable(remesh_bench_parallel parallel_scaling.cpp bench_support.cpp)
target_link_libraries(remesh_bench_parallel PRIVATE remesh::remesh)
target_include_directories(remesh_bench_parallel PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(remesh_bench_parallel PRIVATE REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")

# The static schedule at a given thread count, fixed work (--rounds).
add_executable(remesh_bench_improve improve_scaling.cpp bench_support.cpp)
target_link_libraries(remesh_bench_improve PRIVATE remesh::remesh)
target_include_directories(remesh_bench_improve PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(remesh_bench_improve PRIVATE REMESH_SHARED_MESH_DIR="${REMESH_SHARED_MESHES}")

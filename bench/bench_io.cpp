// Mesh I/O throughput: write and read back a generated ~1M-tet mesh in each
// format (TetGen, Medit, VTU, legacy VTK), in tets per second.
#include "bench_support.hpp"

#include <remesh/mesh_io.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

namespace {

constexpr int kCells = 55;  // 6 * 55^3 = 998,250 tets
const char* const kFormats[] = {"node", "mesh", "vtu", "vtk"};

const remesh::MeshData& big_mesh() {
    static const remesh::MeshData d = remesh::bench::jittered_cube(kCells);
    return d;
}

std::string path_for(long format) {
    return (std::filesystem::temp_directory_path() / ("remesh_bench_io." + std::string(kFormats[format]))).string();
}

void BM_write(benchmark::State& state) {
    const auto& d = big_mesh();
    const std::string path = path_for(state.range(0));
    for (auto _ : state) remesh::write_mesh(path, d);
    state.SetLabel(kFormats[state.range(0)]);
    state.SetItemsProcessed(state.iterations() * static_cast<long>(d.tets.size()));
}
BENCHMARK(BM_write)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_read(benchmark::State& state) {
    const auto& d = big_mesh();
    const std::string path = path_for(state.range(0));
    remesh::write_mesh(path, d);
    for (auto _ : state) {
        const remesh::MeshData back = remesh::read_mesh(path);
        if (back.tets.size() != d.tets.size()) state.SkipWithError("read back a different tet count");
        benchmark::DoNotOptimize(back.tets.data());
    }
    state.SetLabel(kFormats[state.range(0)]);
    state.SetItemsProcessed(state.iterations() * static_cast<long>(d.tets.size()));
}
BENCHMARK(BM_read)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

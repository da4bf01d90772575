// Load + adjacency build and whole-mesh quality
// evaluation on a generated ~1M-tet mesh, in tets per second.
#include "bench_support.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>

namespace {

constexpr int kCells = 55;  // 6 * 55^3 = 998,250 tets

const remesh::MeshData& big_mesh() {
    static const remesh::MeshData d = remesh::bench::jittered_cube(kCells);
    return d;
}

const std::string& big_mesh_file() {
    static const std::string path = [] {
        const std::string base = (std::filesystem::temp_directory_path() / "remesh_bench_1m").string();
        remesh::write_mesh(base + ".node", big_mesh());
        return base;
    }();
    return path;
}

void BM_build_adjacency(benchmark::State& state) {
    const auto& d = big_mesh();
    for (auto _ : state) {
        remesh::TetMesh m = remesh::TetMesh::from_data(d);
        benchmark::DoNotOptimize(m.num_tets());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(d.tets.size()));
    state.counters["tets"] = static_cast<double>(d.tets.size());
}
BENCHMARK(BM_build_adjacency)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_load_tetgen(benchmark::State& state) {
    const std::string& base = big_mesh_file();
    long tets = 0;
    for (auto _ : state) {
        remesh::TetMesh m = remesh::load_mesh(base + ".node");
        tets = m.num_tets();
        benchmark::DoNotOptimize(tets);
    }
    state.SetItemsProcessed(state.iterations() * tets);
}
BENCHMARK(BM_load_tetgen)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_quality_summary(benchmark::State& state) {
    const remesh::TetMesh m = remesh::TetMesh::from_data(big_mesh());
    remesh::QualityOptions q;
    for (auto _ : state) {
        auto s = remesh::summarize_quality(m, q);
        benchmark::DoNotOptimize(s.min_dihedral_deg);
    }
    state.SetItemsProcessed(state.iterations() * m.num_tets());
}
BENCHMARK(BM_quality_summary)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

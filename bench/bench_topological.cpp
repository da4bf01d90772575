// Topological operations (§3.1, §4.2.2): edge-removal and face-removal
// attempts per second on cube10k and rand2 (../shared/meshes; a jittered
// Kuhn cube when absent), and whole TopologicalPass throughput.
#include "bench_support.hpp"

#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "passes/topological_pass.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/tet_mesh.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <string>

namespace {

const char* const kMeshes[] = {"cube10k", "rand2"};

remesh::TetMesh load(int which) {
    const std::string path = remesh::bench::shared_mesh(kMeshes[which]);
    if (!path.empty()) return remesh::load_mesh(path);
    return remesh::TetMesh::from_data(remesh::bench::jittered_cube(which == 0 ? 12 : 8, which == 0 ? 0.2 : 0.45));
}

remesh::TetId random_alive(const remesh::TetMesh& m, std::mt19937& rng) {
    std::uniform_int_distribution<remesh::TetId> T(0, m.tet_capacity() - 1);
    for (;;) {
        const remesh::TetId t = T(rng);
        if (m.tet_alive(t)) return t;
    }
}

// Attempts on random edges (face == false) or faces of an evolving mesh:
// improving operations are applied, so the success rate drops over time.
void run_attempts(benchmark::State& state, bool face) {
    remesh::TetMesh mesh = load(static_cast<int>(state.range(0)));
    state.SetLabel(kMeshes[state.range(0)]);
    std::mt19937 rng(4242);
    remesh::OpStatistics stats;
    remesh::OpContext ctx;
    ctx.stats = &stats;
    long successes = 0;
    for (auto _ : state) {
        const remesh::TetId t = random_alive(mesh, rng);
        const int k = static_cast<int>(rng() % (face ? 4 : 6));
        remesh::OpOutcome out;
        if (face) {
            out = remesh::remove_face(mesh, t, k, ctx);
        } else {
            const auto& v = mesh.tet(t);
            out = remesh::remove_edge(mesh, t, v[remesh::kEdgeVertex[k][0]], v[remesh::kEdgeVertex[k][1]], ctx);
        }
        successes += out.changed;
    }
    state.SetItemsProcessed(state.iterations());
    state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(state.iterations());
}

void BM_edge_removal_attempts(benchmark::State& state) { run_attempts(state, false); }
BENCHMARK(BM_edge_removal_attempts)->Arg(0)->Arg(1)->Iterations(20000);

void BM_face_removal_attempts(benchmark::State& state) { run_attempts(state, true); }
BENCHMARK(BM_face_removal_attempts)->Arg(0)->Arg(1)->Iterations(20000);

// One TopologicalPass over every tet of a fresh copy of the mesh.
void BM_topological_pass(benchmark::State& state) {
    const remesh::TetMesh original = load(static_cast<int>(state.range(0)));
    state.SetLabel(kMeshes[state.range(0)]);
    std::vector<remesh::TetId> all;
    for (remesh::TetId t = 0; t < original.tet_capacity(); ++t)
        if (original.tet_alive(t)) all.push_back(t);
    remesh::OpContext ctx;
    for (auto _ : state) {
        state.PauseTiming();
        remesh::TetMesh mesh = original;
        state.ResumeTiming();
        benchmark::DoNotOptimize(remesh::topological_pass(mesh, all, ctx).size());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long>(all.size()));
}
BENCHMARK(BM_topological_pass)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

// Smoothing benchmarks (§3.2, §4.2.1): one SmoothingPass over a whole mesh
// and over its worst tets, in vertices smoothed per second and quality gained
// per second (sum over moved vertices of the gain of their objective), on
// cube10k and rand2 from ../shared/meshes (a jittered Kuhn cube of similar
// size when they are absent); plus the min-norm-point kernel.
#include "bench_support.hpp"

#include "ops/min_norm_point.hpp"
#include "ops/smoothing.hpp"
#include "passes/smoothing_pass.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/tet_mesh.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

namespace {

using remesh::BoundaryMode;
using remesh::Measure;

struct Input {
    std::string name;
    remesh::TetMesh mesh;
};

// 0: cube10k (or a jittered 14^3 Kuhn cube, 16464 tets), 1: rand2 (or a
// strongly jittered 8^3 Kuhn cube, 3072 tets).
const Input& input(int which) {
    static const std::vector<Input> inputs = [] {
        std::vector<Input> v;
        auto load = [&](const char* name, int n, double jitter) {
            const std::string path = remesh::bench::shared_mesh(name);
            if (!path.empty()) {
                v.push_back({name, remesh::load_mesh(path)});
            } else {
                v.push_back({std::string("kuhn") + std::to_string(n),
                             remesh::TetMesh::from_data(remesh::bench::jittered_cube(n, jitter))});
            }
        };
        load("cube10k", 14, 0.2);
        load("rand2", 8, 0.35);
        return v;
    }();
    return inputs[which];
}

void report(benchmark::State& state, const Input& in, long vertices, long moved, double gain) {
    state.SetLabel(in.name);
    state.counters["vertices_per_s"] = benchmark::Counter(static_cast<double>(vertices), benchmark::Counter::kIsRate);
    state.counters["quality_gain_per_s"] = benchmark::Counter(gain, benchmark::Counter::kIsRate);
    state.counters["moved_fraction"] = vertices ? static_cast<double>(moved) / static_cast<double>(vertices) : 0.0;
}

// args: input, measure, boundary mode
void BM_smoothing_pass(benchmark::State& state) {
    const Input& in = input(static_cast<int>(state.range(0)));
    remesh::OpContext ctx;
    ctx.quality.measure = static_cast<Measure>(state.range(1));
    remesh::SmoothingOptions opt;
    opt.boundary = static_cast<BoundaryMode>(state.range(2));
    remesh::SmoothingPass pass(opt);
    long vertices = 0, moved = 0;
    double gain = 0.0;
    for (auto _ : state) {
        state.PauseTiming();
        remesh::TetMesh mesh = in.mesh;
        state.ResumeTiming();
        const auto r = pass.run_all(mesh, ctx);
        vertices += r.attempted;
        moved += r.moved;
        gain += r.objective_gain;
        benchmark::DoNotOptimize(r.moved);
    }
    report(state, in, vertices, moved, gain);
}
BENCHMARK(BM_smoothing_pass)
    ->ArgNames({"mesh", "measure", "boundary"})
    ->Args({0, static_cast<int>(Measure::biased_min_sine), static_cast<int>(BoundaryMode::constrained)})
    ->Args({0, static_cast<int>(Measure::volume_length), static_cast<int>(BoundaryMode::constrained)})
    ->Args({0, static_cast<int>(Measure::biased_min_sine), static_cast<int>(BoundaryMode::quadric)})
    ->Args({1, static_cast<int>(Measure::biased_min_sine), static_cast<int>(BoundaryMode::constrained)})
    ->Args({1, static_cast<int>(Measure::volume_length), static_cast<int>(BoundaryMode::constrained)})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// SmoothingPass on K = the 2% worst tets (the cavity-improvement use, §3.4.2).
void BM_smoothing_pass_worst(benchmark::State& state) {
    const Input& in = input(static_cast<int>(state.range(0)));
    remesh::OpContext ctx;
    ctx.quality.measure = Measure::biased_min_sine;
    std::vector<remesh::TetId> all;
    std::vector<double> q;
    for (remesh::TetId t = 0; t < in.mesh.tet_capacity(); ++t)
        if (in.mesh.tet_alive(t)) {
            all.push_back(t);
            q.push_back(remesh::tet_quality(in.mesh, t, ctx.quality));
        }
    std::vector<int> order(all.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return q[a] < q[b]; });
    std::vector<remesh::TetId> K;
    for (size_t i = 0; i < std::max<size_t>(1, all.size() / 50); ++i) K.push_back(all[order[i]]);
    remesh::SmoothingPass pass;
    long vertices = 0, moved = 0;
    double gain = 0.0;
    for (auto _ : state) {
        state.PauseTiming();
        remesh::TetMesh mesh = in.mesh;
        state.ResumeTiming();
        const auto r = pass.run(mesh, K, ctx);
        vertices += r.attempted;
        moved += r.moved;
        gain += r.objective_gain;
        benchmark::DoNotOptimize(r.tets.data());
    }
    report(state, in, vertices, moved, gain);
    state.counters["K"] = static_cast<double>(K.size());
}
BENCHMARK(BM_smoothing_pass_worst)->ArgNames({"mesh"})->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

// The search-direction kernel on n random gradients (half of the sets
// contain the origin).
void BM_min_norm_point(benchmark::State& state) {
    const int n = static_cast<int>(state.range(0));
    std::mt19937 rng(1);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<std::vector<remesh::Vec3>> sets(256);
    for (size_t s = 0; s < sets.size(); ++s) {
        const remesh::Vec3 shift = s % 2 ? remesh::Vec3(1.5, 0.5, -0.5) : remesh::Vec3::Zero();
        for (int i = 0; i < n; ++i) sets[s].push_back(shift + remesh::Vec3(g(rng), g(rng), g(rng)));
    }
    size_t k = 0;
    for (auto _ : state) {
        const auto& p = sets[k++ & 255];
        benchmark::DoNotOptimize(remesh::min_norm_point(p.data(), n));
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_min_norm_point)->Arg(2)->Arg(4)->Arg(12)->Arg(30);

}  // namespace

// Deterministic parallel passes (issue 9, speculative rounds,
// src/ops/speculative_rounds.hpp): each pass and a whole improve_mesh run give
// bit-identical meshes and identical operation counts at 1, 2 and 3 threads;
// the mesh stays valid and its worst quality never falls; the per-thread
// copies end in sync with the mesh.
#include <catch2/catch.hpp>

#include "ops/edge_contraction.hpp"
#include "ops/smoothing_pass.hpp"
#include "ops/speculative_rounds.hpp"
#include "ops/topological_pass.hpp"
#include "ops/vertex_insertion.hpp"
#include "support/test_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <functional>
#include <string>

using namespace remesh;

namespace {

const int kThreadCounts[] = {1, 2, 3};

// A jittered Kuhn cube (n = 14: 3,375 vertices, 16,464 tets), classified:
// enough candidates for every pass to use the rounds.
TetMesh jittered_cube(int n, unsigned seed) {
    TetMesh m = TetMesh::from_data(test::jittered_kuhn_cube(n, seed), nullptr, 1);
    classify_boundary(m);
    return m;
}

double worst(const TetMesh& m) {
    double w = 1e300;
    for (TetId t : test::alive_tets(m)) w = std::min(w, tet_quality(m, t, QualityOptions{}));
    return w;
}

// The worst `fraction` of the tets, ascending handle.
std::vector<TetId> worst_tets(const TetMesh& m, double fraction) {
    std::vector<std::pair<double, TetId>> q;
    for (TetId t : test::alive_tets(m)) q.push_back({tet_quality(m, t, QualityOptions{}), t});
    std::sort(q.begin(), q.end());
    std::vector<TetId> out;
    for (std::size_t i = 0; i < q.size() * fraction; ++i) out.push_back(q[i].second);
    std::sort(out.begin(), out.end());
    return out;
}

struct PassRun {
    TetMesh mesh;
    std::vector<TetId> result;
    OpStatistics stats;
};

using Pass = std::function<std::vector<TetId>(TetMesh&, const OpContext&, SpeculativeRounds&)>;

// Runs `pass` on a copy of `start` at each thread count; checks validity,
// monotone worst quality and synced copies; compares with the 1-thread run.
void check_deterministic(const TetMesh& start, const Pass& pass, bool expect_change = true) {
    std::vector<PassRun> runs;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        PassRun r{start, {}, {}};
        OpContext ctx;
        ctx.quality.threads = threads;
        ctx.stats = &r.stats;
        SpeculativeRounds spec;
        r.result = pass(r.mesh, ctx, spec);
        const CheckReport rep = check_mesh(r.mesh);
        INFO(rep.to_string());
        REQUIRE(rep.ok());
        CHECK(r.mesh.journal_depth() == 0);
        CHECK(worst(r.mesh) >= worst(start));
        CHECK(spec.threads() == threads);
        CHECK(spec.copies_in_sync(r.mesh));
        runs.push_back(std::move(r));
    }
    if (expect_change) CHECK_FALSE(runs[0].mesh.bit_identical(start));
    for (std::size_t i = 1; i < runs.size(); ++i) {
        INFO("threads " << kThreadCounts[i] << " vs 1");
        CHECK(runs[i].mesh.bit_identical(runs[0].mesh));
        CHECK(runs[i].result == runs[0].result);
        for (int k = 0; k < static_cast<int>(OpKind::count); ++k) {
            INFO(op_kind_name(static_cast<OpKind>(k)));
            CHECK(runs[i].stats.ops[k].attempts == runs[0].stats.ops[k].attempts);
            CHECK(runs[i].stats.ops[k].successes == runs[0].stats.ops[k].successes);
        }
        CHECK(runs[i].stats.ring_limit_hits == runs[0].stats.ring_limit_hits);
    }
}

}  // namespace

TEST_CASE("assign_changes brings a copy to the journalled state bit-identically", "[core][parallel]") {
    TetMesh m = load_mesh(test::data_path("bar_delaunay.node"));
    TetMesh copy;
    copy.assign_state(m);
    REQUIRE(copy.bit_identical(m));
    const Checkpoint cp = m.checkpoint();
    OpContext ctx;
    ContractionOptions co;
    edge_contraction_pass(m, worst_tets(m, 0.2), co, ctx);      // removes vertices and tets
    insertion_pass(m, worst_tets(m, 0.02), InsertionOptions{}, ctx);  // adds some
    REQUIRE_FALSE(copy.bit_identical(m));
    copy.assign_changes(m, cp);
    CHECK(copy.bit_identical(m));
    m.commit(cp);
    CHECK(copy.bit_identical(m));
}

TEST_CASE("parallel smoothing pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = jittered_cube(14, 7);
    check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        SmoothingPass pass;
        pass.remember_converged(true);
        auto r1 = pass.run_all(m, ctx, &spec);
        auto r2 = pass.run_all(m, ctx, &spec);  // exercises the converged memo
        CHECK(r1.moved > 0);
        CHECK(r2.attempted <= r1.attempted);
        std::vector<TetId> out = r1.tets;
        out.push_back(-1);
        out.insert(out.end(), r2.tets.begin(), r2.tets.end());
        out.push_back(static_cast<TetId>(r1.moved));
        out.push_back(static_cast<TetId>(r2.moved));
        return out;
    });
}

TEST_CASE("parallel topological pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    for (const char* name : {"bar_delaunay.node", "lshape_delaunay.node"}) {
        INFO(name);
        const TetMesh start = load_mesh(test::data_path(name));
        check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
            return topological_pass(m, test::alive_tets(m), ctx, TopologicalPassOptions{}, &spec);
        });
    }
}

TEST_CASE("parallel contraction pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        return edge_contraction_pass(m, test::alive_tets(m), ContractionOptions{}, ctx, &spec);
    });
}

TEST_CASE("parallel insertion pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    const std::vector<TetId> K = worst_tets(start, 0.04);  // 276 tets
    REQUIRE(static_cast<long>(K.size()) >= kInsertionSpeculativeMin);
    check_deterministic(start, [&K](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        return insertion_pass(m, K, InsertionOptions{}, ctx, &spec);
    });
}

TEST_CASE("improve_mesh: same mesh, passes and counts for 1, 2, 3 threads", "[schedule][parallel]") {
    const TetMesh start = jittered_cube(12, 11);
    std::vector<TetMesh> meshes;
    std::vector<ImproveResult> results;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        TetMesh m = start;
        ImproveOptions o;
        o.quality.threads = threads;
        o.parallel_passes = true;
        o.check_each_pass = true;
        o.max_rounds = 2;
        ImproveResult r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        meshes.push_back(std::move(m));
        results.push_back(std::move(r));
    }
    for (std::size_t i = 1; i < meshes.size(); ++i) {
        INFO("threads " << kThreadCounts[i] << " vs 1");
        CHECK(meshes[i].bit_identical(meshes[0]));
        REQUIRE(results[i].passes.size() == results[0].passes.size());
        for (std::size_t p = 0; p < results[0].passes.size(); ++p) {
            CHECK(results[i].passes[p].name == results[0].passes[p].name);
            CHECK(results[i].passes[p].worst_quality == results[0].passes[p].worst_quality);
            CHECK(results[i].passes[p].tets == results[0].passes[p].tets);
        }
        REQUIRE(results[i].operations.size() == results[0].operations.size());
        for (std::size_t k = 0; k < results[0].operations.size(); ++k) {
            CHECK(results[i].operations[k].name == results[0].operations[k].name);
            CHECK(results[i].operations[k].attempts == results[0].operations[k].attempts);
            CHECK(results[i].operations[k].successes == results[0].operations[k].successes);
        }
    }
}

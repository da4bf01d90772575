#include "support/parallel_checks.hpp"

#include "support/test_support.hpp"

#include <catch2/catch.hpp>

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>

#include <algorithm>

namespace remesh::test {

namespace {

struct PassRun {
    TetMesh mesh;
    std::vector<TetId> result;
    OpStatistics stats;
};

}  // namespace

// A jittered Kuhn cube (n = 14: 3,375 vertices, 16,464 tets), classified:
// enough candidates for every pass to use the rounds.
TetMesh classified_jittered_cube(int n, unsigned seed) {
    TetMesh m = TetMesh::from_data(jittered_kuhn_cube(n, seed), nullptr, 1);
    classify_boundary(m);
    return m;
}

double worst(const TetMesh& m) {
    double w = 1e300;
    for (TetId t : alive_tets(m)) w = std::min(w, tet_quality(m, t, QualityOptions{}));
    return w;
}

// The worst `fraction` of the tets, ascending handle.
std::vector<TetId> worst_tets(const TetMesh& m, double fraction) {
    std::vector<std::pair<double, TetId>> q;
    for (TetId t : alive_tets(m)) q.push_back({tet_quality(m, t, QualityOptions{}), t});
    std::sort(q.begin(), q.end());
    std::vector<TetId> out;
    for (std::size_t i = 0; i < q.size() * fraction; ++i) out.push_back(q[i].second);
    std::sort(out.begin(), out.end());
    return out;
}

// Runs `pass` on a copy of `start` at each thread count; checks validity,
// monotone worst quality and synced copies; compares with the 1-thread run.
void check_deterministic(const TetMesh& start, const Pass& pass, bool expect_change) {
    std::vector<PassRun> runs;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        PassRun r{start, {}, {}};
        OpContext ctx;
        ctx.threads = threads;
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

}  // namespace remesh::test

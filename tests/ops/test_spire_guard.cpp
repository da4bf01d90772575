// The spire guard (OpContext::min_volume_length): no operation leaves a tet it
// creates or reshapes with a volume-length measure below min(floor, the worst
// one among the tets it replaces or reshapes) — checked around every single
// operation on a strongly sheared mesh, where the same operations without the
// guard do create such tets (so the check is not vacuous).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "ops/smoothing.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_generators.hpp>

#include <algorithm>
#include <limits>
#include <random>

using namespace remesh;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double volume_length(const TetMesh& m, TetId t) {
    QualityOptions q;
    q.measure = Measure::volume_length;
    return tet_quality(m, t, q);
}

// A 4×4×4 Kuhn grid sheared by 3 along x over its height and jittered: the
// elongated tets invite operations whose best dihedral-angle result is a
// spire.
TetMesh sheared_grid() {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.12, 0.12);
    MeshData d = kuhn_grid_mesh({4, 4, 4}, [&](int i, int j, int k) {
        const double x = i / 4.0, y = j / 4.0, z = k / 4.0;
        const bool inside = i > 0 && i < 4 && j > 0 && j < 4 && k > 0 && k < 4;
        const Vec3 p(x + 3.0 * z, y, z);
        return inside ? Vec3(p + Vec3(jitter(rng), jitter(rng), jitter(rng)) / 4.0) : p;
    });
    TetMesh m = TetMesh::from_data(d);
    classify_boundary(m, ClassificationOptions{});
    return m;
}

std::vector<std::pair<VertexId, VertexId>> edge_list(const TetMesh& m) {
    std::vector<std::pair<VertexId, VertexId>> e;
    for (TetId t : test::alive_tets(m)) {
        const TetVertices& v = m.tet(t);
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) e.emplace_back(std::min(v[i], v[j]), std::max(v[i], v[j]));
    }
    std::sort(e.begin(), e.end());
    e.erase(std::unique(e.begin(), e.end()), e.end());
    return e;
}

struct GuardCount {
    long changes = 0, below = 0;  // operations that changed the mesh; of them, left a tet below the reference
};

// Runs op(i) for i in [0, n) one at a time and checks the rule around each change.
template <class Op>
GuardCount run_checked(TetMesh& m, double floor, int n, Op&& op) {
    GuardCount c;
    std::vector<double> before;
    for (int i = 0; i < n; ++i) {
        before.assign(m.tet_capacity(), kInf);
        for (TetId t = 0; t < m.tet_capacity(); ++t)
            if (m.tet_alive(t)) before[t] = volume_length(m, t);
        const OpOutcome o = op(i);
        if (!o.changed) continue;
        ++c.changes;
        // The tets it replaced, and (smoothing) the reshaped ones, at their state before.
        double reference = floor;
        for (TetId t : o.removed)
            if (t < static_cast<TetId>(before.size())) reference = std::min(reference, before[t]);
        for (TetId t : o.created)
            if (t < static_cast<TetId>(before.size())) reference = std::min(reference, before[t]);
        double worst = kInf;
        for (TetId t : o.created)
            if (m.tet_alive(t)) worst = std::min(worst, volume_length(m, t));
        c.below += worst < reference;
    }
    return c;
}

// The operations run with guard `guard` (0: off); the rule is checked with `floor`.
GuardCount all_operations(double guard, double floor) {
    TetMesh m = sheared_grid();
    OpContext ctx;
    ctx.min_volume_length = guard;
    GuardCount total;
    auto add = [&](const GuardCount& g) { total.changes += g.changes, total.below += g.below; };
    const auto edges = edge_list(m);
    add(run_checked(m, floor, static_cast<int>(edges.size()), [&](int i) {
        return remove_edge(m, edges[i].first, edges[i].second, ctx);
    }));
    std::vector<std::pair<TetId, int>> faces;
    for (TetId t : test::alive_tets(m))
        for (int f = 0; f < 4; ++f) faces.emplace_back(t, f);
    add(run_checked(m, floor, static_cast<int>(faces.size()), [&](int i) {
        return m.tet_alive(faces[i].first) ? remove_face(m, faces[i].first, faces[i].second, ctx) : OpOutcome{};
    }));
    SmoothingOptions so;
    add(run_checked(m, floor, m.vertex_capacity(), [&](int v) {
        return m.vertex_alive(v) ? smooth_vertex(m, v, so, ctx) : OpOutcome{};
    }));
    ContractionOptions co;
    const auto edges2 = edge_list(m);
    add(run_checked(m, floor, static_cast<int>(edges2.size()), [&](int i) {
        const auto [a, b] = edges2[i];
        return m.vertex_alive(a) && m.vertex_alive(b) ? contract_edge(m, a, b, co, ctx) : OpOutcome{};
    }));
    InsertionOptions io;
    const auto edges3 = edge_list(m);
    add(run_checked(m, floor, static_cast<int>(edges3.size()), [&](int i) {
        const auto [a, b] = edges3[i];
        return m.vertex_alive(a) && m.vertex_alive(b) ? split_edge(m, a, b, io, ctx) : OpOutcome{};
    }));
    const CheckReport rep = check_mesh(m);
    INFO((rep.ok() ? std::string() : rep.problems.front()));
    REQUIRE(rep.ok());
    return total;
}

}  // namespace

TEST_CASE("spire guard: no operation leaves a tet below min(floor, the worst it replaced)", "[ops][spire]") {
    const double floor = 0.05;
    const GuardCount guarded = all_operations(floor, floor);
    INFO("guarded: " << guarded.changes << " changes");
    CHECK(guarded.changes > 50);
    CHECK(guarded.below == 0);
    // The same operations without the guard do go below: the check can fail.
    const GuardCount unguarded = all_operations(0.0, floor);
    INFO("unguarded: " << unguarded.changes << " changes, " << unguarded.below << " below");
    CHECK(unguarded.below > 0);
}

// Size limits on every local operation (§6.2; rule in size/size_limits.hpp):
// instrumented checks that no accepted operation leaves a created edge out
// of range or moves a changed edge further out of range.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "passes/contraction_pass.hpp"
#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "ops/smoothing.hpp"
#include "passes/smoothing_pass.hpp"
#include "passes/topological_pass.hpp"
#include "passes/vertex_insertion.hpp"
#include "size/size_limits.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>

#include <algorithm>
#include <map>

using namespace remesh;

namespace {

using EdgeKey = std::pair<VertexId, VertexId>;
struct EdgeState {
    Vec3 a, b;
};

std::map<EdgeKey, EdgeState> edge_map(const TetMesh& m) {
    std::map<EdgeKey, EdgeState> e;
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) continue;
        const auto& v = m.tet(t);
        for (const auto& k : kEdgeVertex) {
            const VertexId a = std::min(v[k[0]], v[k[1]]), b = std::max(v[k[0]], v[k[1]]);
            e[{a, b}] = {m.point(a), m.point(b)};
        }
    }
    return e;
}

// Violations of the rule between two states: created edges out of range,
// changed edges further out. (Vertex handles are stable: a removed vertex's
// handle is only reused by a later insertion, whose edges are all created;
// to be safe, an edge whose endpoints are both new positions counts as created.)
struct Violations {
    long created = 0, changed = 0, touched = 0;
};
// Created edges are checked against [s, l] widened by every edge before
// (a superset of any operation's neighbourhood, so exact where the mesh is
// in range); changed edges edge by edge.
Violations compare(const std::map<EdgeKey, EdgeState>& before, const std::map<EdgeKey, EdgeState>& after,
                   const SizeLimits& L, bool per_edge = true) {
    Violations v;
    double lo = L.shortest, hi = L.longest;
    for (const auto& [k, s] : before) L.widen(L.ratio(s.a, s.b), lo, hi);
    for (const auto& [k, s] : after) {
        auto it = before.find(k);
        const double r1 = L.ratio(s.a, s.b);
        if (it == before.end() || (!per_edge && !(it->second.a == s.a && it->second.b == s.b))) {
            ++v.touched;
            if (r1 < lo - 1e-12 || r1 > hi + 1e-12) ++v.created;
            continue;
        }
        if (it->second.a == s.a && it->second.b == s.b) continue;
        ++v.touched;
        const double r0 = L.ratio(it->second.a, it->second.b);
        if (r1 < std::min(L.shortest, r0) - 1e-12 || r1 > std::max(L.longest, r0) + 1e-12) ++v.changed;
    }
    return v;
}

// Runs op(i) for i in [0, n) one at a time; after each change, compares the
// edges with the state before it.
template <class Op>
Violations instrumented(TetMesh& m, const SizeLimits& L, int n, Op&& op, long& changes) {
    Violations total;
    auto before = edge_map(m);
    for (int i = 0; i < n; ++i) {
        if (!op(i)) continue;
        ++changes;
        auto after = edge_map(m);
        const Violations v = compare(before, after, L);
        total.created += v.created;
        total.changed += v.changed;
        total.touched += v.touched;
        before = std::move(after);
    }
    return total;
}

struct Scenario {
    TetMesh mesh;
    SizeLimits limits;
};

// cube1k (optionally stretched along x, a "deformed" mesh with many edges
// already out of range), limits around its median edge length. s <= 0:
// the tightest range that holds every input edge (the rule is then exactly
// §6.2 everywhere).
Scenario scenario(double stretch, double s, double l) {
    MeshData d = read_mesh(test::data_path("cube1k.node"));
    const TetMesh m0 = TetMesh::from_data(d);
    const double median = median_edge_length(m0);
    if (s <= 0) {
        const EdgeLengthSummary e = summarize_edge_lengths(m0, SizeField::constant(median), 0.5, 1.5);
        s = e.min_ratio * (1 - 1e-9);
        l = e.max_ratio * (1 + 1e-9);
    }
    for (Vec3& p : d.points) p.x() *= stretch;
    Scenario sc{TetMesh::from_data(d), SizeLimits(SizeField::constant(median), s, l)};
    return sc;
}

std::vector<EdgeKey> edge_list(const TetMesh& m) {
    std::vector<EdgeKey> out;
    for (const auto& [k, s] : edge_map(m)) out.push_back(k);
    return out;
}

}  // namespace

TEST_CASE("size limit rule: created edges in range, changed edges never further out", "[size]") {
    const SizeLimits L(SizeField::constant(1.0), 0.5, 1.5);
    const Vec3 o = Vec3::Zero();
    CHECK(L.created_ok(o, Vec3(1, 0, 0)));
    CHECK(L.created_ok(o, Vec3(0.5, 0, 0)));
    CHECK_FALSE(L.created_ok(o, Vec3(0.49, 0, 0)));
    CHECK_FALSE(L.created_ok(o, Vec3(1.51, 0, 0)));
    // An in-range edge must stay in range.
    CHECK(L.changed_ok(o, Vec3(1, 0, 0), o, Vec3(1.4, 0, 0)));
    CHECK_FALSE(L.changed_ok(o, Vec3(1, 0, 0), o, Vec3(1.6, 0, 0)));
    // A too-long edge may shorten (still too long) but not lengthen.
    CHECK(L.changed_ok(o, Vec3(3, 0, 0), o, Vec3(2, 0, 0)));
    CHECK(L.changed_ok(o, Vec3(3, 0, 0), o, Vec3(3, 0, 0)));
    CHECK_FALSE(L.changed_ok(o, Vec3(3, 0, 0), o, Vec3(3.1, 0, 0)));
    // ... and may cross into the range but not beyond it to too short.
    CHECK(L.changed_ok(o, Vec3(3, 0, 0), o, Vec3(0.6, 0, 0)));
    CHECK_FALSE(L.changed_ok(o, Vec3(3, 0, 0), o, Vec3(0.4, 0, 0)));
    // A too-short edge may lengthen, not shorten.
    CHECK(L.changed_ok(o, Vec3(0.2, 0, 0), o, Vec3(0.3, 0, 0)));
    CHECK_FALSE(L.changed_ok(o, Vec3(0.2, 0, 0), o, Vec3(0.1, 0, 0)));
    // Neighbourhood bounds: [s, l] widened by the edges of the given tets.
    {
        TetMesh m = TetMesh::from_data(test::kuhn_cube(1));  // edges 1, √2, √3
        const SizeLimits U(SizeField::constant(1.0), 0.9, 1.2);
        const SizeBounds b = neighbourhood_bounds(m, U, test::alive_tets(m));
        CHECK(b.lo == 0.9);
        CHECK(b.hi == Approx(std::sqrt(3.0)));
        CHECK(b.within(1.7));
        CHECK_FALSE(b.within(1.8));
        CHECK_FALSE(b.within(0.8));
    }
    // ℓ at the midpoint: with ℓ(x) = 1 + x, an edge near x = 2 has ℓ = 3.
    const SizeLimits G(SizeField::from_function([](const Vec3& x) { return 1.0 + x.x(); }), 0.5, 1.5);
    CHECK(G.created_ok(Vec3(1.0, 0, 0), Vec3(3.0, 0, 0)));                   // 2 / 3
    CHECK_FALSE(G.created_ok(Vec3(1.9, 0, 0), Vec3(2.1, 0, 0)));             // 0.2 / 3
    CHECK(G.ratio(Vec3(0, 0, 0), Vec3(0, 0, 1)) == Approx(1.0));             // midpoint x = 0
    // Where ℓ is invalid, edges are not limited.
    const SizeLimits N(SizeField::from_function([](const Vec3&) { return -1.0; }), 0.5, 1.5);
    CHECK(N.created_ok(o, Vec3(100, 0, 0)));
}

TEST_CASE("every operation respects the size limits (instrumented)", "[size]") {
    // Tight limits so that many operations would violate them; also on a
    // stretched mesh where many edges are out of range before anything runs.
    for (double stretch : {1.0, 1.8}) {
        INFO("stretch " << stretch);
        Scenario sc = stretch == 1.0 ? scenario(1.0, 0.0, 0.0) : scenario(stretch, 0.8, 1.25);
        TetMesh& m = sc.mesh;
        const SizeLimits& L = sc.limits;
        OpContext ctx;
        ctx.size_limits = &L;
        long changes = 0, total_changes = 0;

        // Edge removal on every edge.
        auto edges = edge_list(m);
        Violations v = instrumented(m, L, static_cast<int>(edges.size()), [&](int i) {
            return remove_edge(m, edges[i].first, edges[i].second, ctx).changed;
        }, changes);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        total_changes += changes;
        const long edge_removals = changes;
        changes = 0;

        // Face removal (2-3, multi-face, 2-2) on every face of every tet.
        std::vector<std::pair<TetId, int>> faces;
        for (TetId t : test::alive_tets(m))
            for (int f = 0; f < 4; ++f) faces.emplace_back(t, f);
        v = instrumented(m, L, static_cast<int>(faces.size()), [&](int i) {
            const auto [t, f] = faces[i];
            if (!m.tet_alive(t)) return false;
            return remove_face(m, t, f, ctx).changed;
        }, changes);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        total_changes += changes;
        changes = 0;

        // Smoothing of every vertex (interior and constrained boundary).
        SmoothingOptions so;
        v = instrumented(m, L, m.vertex_capacity(), [&](int i) {
            return m.vertex_alive(i) && smooth_vertex(m, i, so, ctx).changed;
        }, changes);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        CHECK(changes > 0);
        total_changes += changes;
        changes = 0;

        // Contraction, quality-sensitive and quality-insensitive.
        for (bool sensitive : {true, false}) {
            OpContext c = ctx;
            c.require_improvement = sensitive;
            edges = edge_list(m);
            ContractionOptions co;
            v = instrumented(m, L, static_cast<int>(edges.size()), [&](int i) {
                return m.vertex_alive(edges[i].first) && m.vertex_alive(edges[i].second) &&
                       contract_edge(m, edges[i].first, edges[i].second, co, c).changed;
            }, changes);
            CHECK(v.created == 0);
            CHECK(v.changed == 0);
            total_changes += changes;
            changes = 0;
        }

        // Insertion (barycenters, boundary points; with cavity improvement),
        // and edge splits with vertex-keeping cavities (size control).
        InsertionOptions io;
        auto tets = test::alive_tets(m);
        tets.resize(std::min<size_t>(tets.size(), 300));
        v = instrumented(m, L, static_cast<int>(tets.size()), [&](int i) {
            if (!m.tet_alive(tets[i])) return false;
            const long before = m.num_vertices();
            insertion_pass(m, {tets[i]}, io, ctx);
            return m.num_vertices() != before || true;
        }, changes);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        InsertionOptions split_opt;
        split_opt.cavity.keep_vertices = true;
        OpContext insensitive = ctx;
        insensitive.require_improvement = false;
        edges = edge_list(m);
        edges.resize(std::min<size_t>(edges.size(), 300));
        long splits = 0;
        v = instrumented(m, L, static_cast<int>(edges.size()), [&](int i) {
            const long nv = m.num_vertices();
            const bool ok = split_edge(m, edges[i].first, edges[i].second, split_opt, insensitive).changed;
            if (ok) {
                CHECK(m.num_vertices() == nv + 1);  // the cavity deleted no vertex
                CHECK(m.find_edge_tet(edges[i].first, edges[i].second) == kNone);
                ++splits;
            }
            return ok;
        }, changes);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        total_changes += splits;

        CHECK(edge_removals > 0);   // the limits do not block everything...
        CHECK(L.rejections > 0);    // ... but they do reject operations
        CHECK(check_mesh(m).ok());
        INFO("changes " << total_changes << ", rejections " << L.rejections.load());
        CHECK(total_changes > 50);
    }
}

TEST_CASE("without limits the same operations would violate them (the check is not vacuous)", "[size]") {
    Scenario sc = scenario(1.0, 0.0, 0.0);
    TetMesh& m = sc.mesh;
    OpContext ctx;  // no limits
    auto edges = edge_list(m);
    long changes = 0;
    const Violations v = instrumented(m, sc.limits, static_cast<int>(edges.size()), [&](int i) {
        return remove_edge(m, edges[i].first, edges[i].second, ctx).changed;
    }, changes);
    CHECK(v.created > 0);
    SmoothingOptions so;
    const Violations w = instrumented(m, sc.limits, m.vertex_capacity(), [&](int i) {
        return m.vertex_alive(i) && smooth_vertex(m, i, so, ctx).changed;
    }, changes);
    CHECK(w.changed > 0);
}

TEST_CASE("passes under size limits keep the global invariant", "[size]") {
    // Composed over passes: an edge that existed initially ends in
    // [min(s, ρ0), max(l, ρ0)] unless recreated; every edge ends within the
    // initial extremes widened to [s, l] (created edges never go beyond them).
    for (double stretch : {1.0, 0.6, 1.7}) {
        INFO("stretch " << stretch);
        Scenario sc = stretch == 1.0 ? scenario(1.0, 0.0, 0.0) : scenario(stretch, 0.7, 1.4);
        TetMesh& m = sc.mesh;
        OpContext ctx;
        ctx.size_limits = &sc.limits;
        const auto start = edge_map(m);
        SmoothingPass sp;
        sp.run_all(m, ctx);
        topological_pass(m, test::alive_tets(m), ctx);
        edge_contraction_pass(m, test::alive_tets(m), {}, ctx);
        auto k = test::alive_tets(m);
        k.resize(std::min<size_t>(k.size(), 100));
        insertion_pass(m, k, {}, ctx);
        const Violations v = compare(start, edge_map(m), sc.limits, false);
        CHECK(v.created == 0);
        CHECK(v.changed == 0);
        CHECK(v.touched > 0);
        CHECK(check_mesh(m).ok());
    }
}

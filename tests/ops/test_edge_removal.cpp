// Edge removal (§3.1.1): 3-2, 4-4 and 7-ring removals, flat boundary edges,
// Klincsek's DP against brute-force enumeration, rollback.
#include <catch2/catch.hpp>

#include "ops/edge_removal.hpp"
#include "ops/topo_checks.hpp"
#include "support/test_support.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/predicates.hpp>

#include <functional>
#include <random>

using namespace remesh;
using namespace remesh::test;

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Runs remove_edge(0, 1) on the mesh and checks every property of a valid
// domain-preserving improving operation; returns the outcome.
OpOutcome check_edge_removal(const MeshData& data, size_t expect_created, bool boundary_op) {
    TetMesh mesh = TetMesh::from_data(data);
    const TetMesh before = mesh;
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    const double vol = total_volume(mesh), worst = worst_quality(mesh);
    const int m = mesh.num_tets();
    // Outer checkpoint: rollback must restore the exact previous mesh.
    const Checkpoint outer = mesh.checkpoint();
    OpOutcome out = remove_edge(mesh, 0, 1, ctx);
    REQUIRE(out.changed);
    CHECK(out.removed.size() == static_cast<size_t>(m));
    CHECK(out.created.size() == expect_created);
    const auto rep = check_mesh(mesh);
    INFO(rep.to_string());
    CHECK(rep.ok());
    CHECK(mesh.find_edge_tet(0, 1) == kNone);
    CHECK(total_volume(mesh) == Approx(vol).epsilon(1e-12));
    CHECK(worst_quality(mesh) > worst);
    if (boundary_op) CHECK(same_boundary_point_set(before, mesh));
    else CHECK(same_boundary_faces(before, mesh));
    const OpKind kind = boundary_op ? OpKind::boundary_edge_removal : OpKind::edge_removal;
    CHECK(stats[kind].attempts == 1);
    CHECK(stats[kind].successes == 1);
    mesh.rollback(outer);
    CHECK(mesh.bit_identical(before));
    return out;
}

// Value of one triangulation, as defined for the DP.
double triangulation_value(const std::vector<Vec3>& r, const Vec3& a, const Vec3& b,
                           const std::vector<std::array<int, 3>>& tris, const QualityOptions& q) {
    double v = std::numeric_limits<double>::infinity();
    for (const auto& t : tris) {
        const Vec3 &ri = r[t[0]], &rj = r[t[1]], &rk = r[t[2]];
        if (orient3d(ri, rj, rk, b) <= 0 || orient3d(ri, rk, rj, a) <= 0) return kNegInf;
        v = std::min({v, tet_quality(q, ri, rj, rk, b), tet_quality(q, ri, rk, rj, a)});
    }
    return v;
}

// Every triangulation of the polygon i..j (chord i-j), by recursion on the apex of i-j.
void enumerate(int i, int j, std::vector<std::array<int, 3>>& cur,
               const std::function<void(std::vector<std::array<int, 3>>&)>& done) {
    if (j - i < 2) {
        done(cur);
        return;
    }
    for (int k = i + 1; k < j; ++k) {
        cur.push_back({i, k, j});
        enumerate(i, k, cur, [&](std::vector<std::array<int, 3>>& c1) { enumerate(k, j, c1, done); });
        cur.pop_back();
    }
}

}  // namespace

TEST_CASE("3-2 flip removes an edge with three tets", "[ops][edge_removal]") {
    const auto ring = circle_ring({0, 120, 240}, {0.05, -0.03, 0.02});
    check_edge_removal(ring_mesh(Vec3(0.02, -0.01, -1.4), Vec3(-0.03, 0.02, 1.4), ring, true), 2, false);
}

TEST_CASE("4-4 flip removes an edge with four tets", "[ops][edge_removal]") {
    const auto ring = circle_ring({0, 95, 180, 275}, {0.1, -0.05, 0.08, 0.0});
    check_edge_removal(ring_mesh(Vec3(0.01, 0.0, -1.6), Vec3(0.0, 0.02, 1.6), ring, true), 4, false);
}

TEST_CASE("7-ring edge removal creates ten tets (Figure 3.3)", "[ops][edge_removal]") {
    const auto ring = circle_ring({0, 50, 101, 155, 210, 258, 310}, {0.15, -0.1, 0.2, 0.0, -0.15, 0.1, -0.05});
    check_edge_removal(ring_mesh(Vec3(0.05, 0.02, -4), Vec3(-0.03, 0.01, 4), ring, true), 10, false);
}

TEST_CASE("flat boundary edge removal creates 2m-2 tets", "[ops][edge_removal]") {
    // Half ring: the boundary faces (a,b,r_0), (a,b,r_3) lie in the plane y = 0.
    auto ring = circle_ring({0, 60, 120, 180}, {0.0, 0.1, -0.1, 0.0});
    ring.back() = Vec3(-1, 0, 0);  // exactly in the plane (sin 180° is not 0 in floating point)
    const Vec3 a(0.1, 0, -3), b(-0.05, 0, 3);
    MeshData d = ring_mesh(a, b, ring, false);

    SECTION("same markers: removed, marker carried to the new boundary faces") {
        d.faces = {{{0, 1, 2}, 7}, {{0, 1, 5}, 7}};
        check_edge_removal(d, 4, true);
        TetMesh mesh = TetMesh::from_data(d);
        OpContext ctx;
        REQUIRE(remove_edge(mesh, 0, 1, ctx).changed);
        int marked = 0;
        for (const BFace& f : boundary_faces(mesh)) marked += f.marker == 7;
        CHECK(marked == 2);
    }
    SECTION("different markers: refused") {
        d.faces = {{{0, 1, 2}, 1}, {{0, 1, 5}, 2}};
        TetMesh mesh = TetMesh::from_data(d);
        const TetMesh before = mesh;
        OpStatistics stats;
        OpContext ctx;
        ctx.stats = &stats;
        CHECK_FALSE(remove_edge(mesh, 0, 1, ctx).changed);
        CHECK(stats[OpKind::boundary_edge_removal].attempts == 0);
        CHECK(mesh.bit_identical(before));
    }
    SECTION("bent boundary (not 180 degrees): refused") {
        d.points[5] = Vec3(-1, 0.01, 0);
        TetMesh mesh = TetMesh::from_data(d);
        const TetMesh before = mesh;
        OpContext ctx;
        CHECK_FALSE(remove_edge(mesh, 0, 1, ctx).changed);
        CHECK(mesh.bit_identical(before));
    }
    SECTION("boundary edge removal disabled: refused") {
        TetMesh mesh = TetMesh::from_data(d);
        OpContext ctx;
        EdgeRemovalOptions opt;
        opt.boundary = false;
        CHECK_FALSE(remove_edge(mesh, 0, 1, ctx, opt).changed);
    }
}

TEST_CASE("edge removal refuses non-improving and inverting configurations", "[ops][edge_removal]") {
    // A short edge with a wide 3-ring: the 3-2 flip would create flat tets.
    const auto ring = circle_ring({0, 120, 240});
    TetMesh mesh = TetMesh::from_data(ring_mesh(Vec3(0, 0, -0.2), Vec3(0, 0, 0.2), ring, true));
    const TetMesh before = mesh;
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    CHECK_FALSE(remove_edge(mesh, 0, 1, ctx).changed);
    CHECK(mesh.bit_identical(before));
    CHECK(stats[OpKind::edge_removal].attempts == 1);
    CHECK(stats[OpKind::edge_removal].successes == 0);

    SECTION("without the improvement requirement the valid flip is done") {
        ctx.require_improvement = false;
        CHECK(remove_edge(mesh, 0, 1, ctx).changed);
        CHECK(check_mesh(mesh).ok());
    }
    SECTION("a twisted 4-ring where no triangulation is positive") {
        // Ring heights alternate +-0.5 around a short edge: either diagonal
        // passes above b or below a, so one of its new tets is inverted.
        const auto r4 = circle_ring({0, 90, 180, 270}, {0.5, -0.5, 0.5, -0.5});
        TetMesh m4 = TetMesh::from_data(ring_mesh(Vec3(0, 0, -0.4), Vec3(0, 0, 0.4), r4, true));
        const TetMesh b4 = m4;
        ctx.require_improvement = false;
        CHECK_FALSE(remove_edge(m4, 0, 1, ctx).changed);
        CHECK(m4.bit_identical(b4));
    }
    SECTION("accept callback rejects: rolled back") {
        ctx.require_improvement = false;
        ctx.accept = [](const TetMesh&, const std::vector<TetId>&) { return false; };
        CHECK_FALSE(remove_edge(mesh, 0, 1, ctx).changed);
        CHECK(mesh.bit_identical(before));
    }
}

TEST_CASE("edge removal never mixes regions", "[ops][edge_removal]") {
    const auto ring = circle_ring({0, 120, 240}, {0.05, -0.03, 0.02});
    MeshData d = ring_mesh(Vec3(0.02, -0.01, -1.4), Vec3(-0.03, 0.02, 1.4), ring, true);
    d.tet_labels = {1, 1, 2};  // edge ab lies on the interface of regions 1 and 2
    TetMesh mesh = TetMesh::from_data(d);
    const TetMesh before = mesh;
    OpContext ctx;
    CHECK_FALSE(remove_edge(mesh, 0, 1, ctx).changed);
    CHECK(mesh.bit_identical(before));
    d.tet_labels = {2, 2, 2};
    TetMesh one = TetMesh::from_data(d);
    REQUIRE(remove_edge(one, 0, 1, ctx).changed);
    for (TetId t = 0; t < one.tet_capacity(); ++t)
        if (one.tet_alive(t)) CHECK(one.tet_label(t) == 2);
}

TEST_CASE("ring size limit is honoured and counted", "[ops][edge_removal]") {
    const auto ring = circle_ring({0, 50, 101, 155, 210, 258, 310});
    TetMesh mesh = TetMesh::from_data(ring_mesh(Vec3(0, 0, -4), Vec3(0, 0, 4), ring, true));
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    EdgeRemovalOptions opt;
    opt.max_ring = 6;
    CHECK_FALSE(remove_edge(mesh, 0, 1, ctx, opt).changed);
    CHECK(stats.ring_limit_hits == 1);
    CHECK(stats[OpKind::edge_removal].attempts == 0);
    opt.max_ring = 7;
    CHECK(remove_edge(mesh, 0, 1, ctx, opt).changed);
}

TEST_CASE("Klincsek DP equals brute-force enumeration of triangulations", "[ops][edge_removal]") {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> U(-1, 1);
    const QualityOptions q;
    int compared = 0, valid = 0;
    for (int n = 3; n <= 8; ++n)
        for (int trial = 0; trial < 60; ++trial) {
            // Random star-shaped ring around the z axis (sometimes not convex),
            // random apexes near the axis.
            std::vector<Vec3> r;
            for (int i = 0; i < n; ++i) {
                const double t = 2 * 3.14159265358979 * (i + 0.4 * U(rng)) / n;
                const double rad = 1 + 0.5 * U(rng);
                r.emplace_back(rad * std::cos(t), rad * std::sin(t), 0.4 * U(rng));
            }
            const Vec3 a(0.2 * U(rng), 0.2 * U(rng), -0.3 - 2 * std::abs(U(rng)));
            const Vec3 b(0.2 * U(rng), 0.2 * U(rng), 0.3 + 2 * std::abs(U(rng)));
            double brute = kNegInf;
            std::vector<std::array<int, 3>> cur;
            enumerate(0, n - 1, cur, [&](std::vector<std::array<int, 3>>& tris) {
                brute = std::max(brute, triangulation_value(r, a, b, tris, q));
            });
            const RingTriangulation dp = optimal_ring_triangulation(r, a, b, q);
            CHECK(dp.quality == brute);
            if (dp.valid()) {
                ++valid;
                CHECK(dp.triangles.size() == static_cast<size_t>(n - 2));
                CHECK(triangulation_value(r, a, b, dp.triangles, q) == dp.quality);
                // A threshold at the optimum excludes everything; just below keeps it.
                CHECK_FALSE(optimal_ring_triangulation(r, a, b, q, dp.quality).valid());
            }
            ++compared;
        }
    CHECK(compared == 360);
    CHECK(valid > 100);
}

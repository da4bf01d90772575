// Face removal (§3.1.2): 2-3 flip, multi-face removal (tree DP against brute
// force), 2-2 flip on a flat boundary, rollback.
#include <catch2/catch.hpp>

#include "ops/face_removal.hpp"
#include "ops/topo_checks.hpp"
#include "support/test_support.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/predicates.hpp>

#include <random>

using namespace remesh;
using namespace remesh::test;

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// Tet t and local face f of the face (u, v, w) whose tet has apex `apex`.
bool find_face(const TetMesh& m, VertexId u, VertexId v, VertexId w, VertexId apex, TetId& t, int& f) {
    for (t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) continue;
        const int la = m.local_index(t, apex);
        if (la >= 0 && m.local_index(t, u) >= 0 && m.local_index(t, v) >= 0 && m.local_index(t, w) >= 0) {
            f = la;
            return true;
        }
    }
    return false;
}

// Best set by enumerating every subset containing face 0 that is connected and
// whose induced dual graph is a tree (a disk with all vertices on its boundary).
double brute_face_set(const SandwichedFaces& g) {
    const int n = static_cast<int>(g.faces.size());
    double best = kNegInf;
    for (unsigned mask = 1; mask < (1u << n); mask += 2) {
        auto in = [&](int j) { return j >= 0 && ((mask >> j) & 1u); };
        int size = 0, edges = 0;
        double value = std::numeric_limits<double>::infinity();
        for (int i = 0; i < n; ++i) {
            if (!in(i)) continue;
            ++size;
            for (int e = 0; e < 3; ++e) {
                const int j = g.faces[i].nbr[e];
                if (in(j)) edges += j > i;
                else value = std::min(value, g.faces[i].q[e]);
            }
        }
        if (edges != size - 1) continue;
        std::vector<int> stack{0};
        unsigned seen = 1;
        while (!stack.empty()) {
            const int i = stack.back();
            stack.pop_back();
            for (int j : g.faces[i].nbr)
                if (in(j) && !((seen >> j) & 1u)) {
                    seen |= 1u << j;
                    stack.push_back(j);
                }
        }
        if (seen == mask) best = std::max(best, value);
    }
    return best;
}

// Random dual graph with n faces: a random tree, plus one extra edge (a
// cycle) if `cycle`. Like real sandwiched faces, every shared edge is positive
// from at most one side when `one_sided`.
SandwichedFaces random_graph(std::mt19937& rng, int n, bool cycle, bool one_sided) {
    std::uniform_real_distribution<double> U(0, 1);
    SandwichedFaces g;
    g.faces.resize(n);
    for (auto& f : g.faces)
        for (double& q : f.q) q = U(rng) < 0.1 ? kNegInf : U(rng);
    auto free_slot = [&](int i) {
        for (int e = 0; e < 3; ++e)
            if (g.faces[i].nbr[e] < 0) return e;
        return -1;
    };
    auto link = [&](int i, int j) {
        const int ei = free_slot(i), ej = free_slot(j);
        g.faces[i].nbr[ei] = j;
        g.faces[j].nbr[ej] = i;
        if (one_sided) (U(rng) < 0.5 ? g.faces[i].q[ei] : g.faces[j].q[ej]) = kNegInf;
    };
    for (int k = 1; k < n; ++k) {
        int p;
        do p = static_cast<int>(U(rng) * k);
        while (free_slot(p) < 0);
        link(p, k);
    }
    if (cycle)
        for (int tries = 0; tries < 50; ++tries) {
            const int i = static_cast<int>(U(rng) * n), j = static_cast<int>(U(rng) * n);
            if (i == j || free_slot(i) < 0 || free_slot(j) < 0) continue;
            if (std::count(g.faces[i].nbr.begin(), g.faces[i].nbr.end(), j)) continue;
            link(i, j);
            break;
        }
    return g;
}

// Performs remove_face on (t, f) and checks the invariants of an interior op.
OpOutcome check_face_removal(TetMesh& mesh, TetId t, int f, OpContext& ctx, const FaceRemovalOptions& opt,
                             bool boundary_op) {
    const TetMesh before = mesh;
    const double vol = total_volume(mesh), worst = worst_quality(mesh);
    const Checkpoint outer = mesh.checkpoint();
    OpOutcome out = remove_face(mesh, t, f, ctx, opt);
    REQUIRE(out.changed);
    const auto rep = check_mesh(mesh);
    INFO(rep.to_string());
    CHECK(rep.ok());
    CHECK(total_volume(mesh) == Approx(vol).epsilon(1e-12));
    CHECK(worst_quality(mesh) > worst);
    if (boundary_op) CHECK(same_boundary_point_set(before, mesh));
    else CHECK(same_boundary_faces(before, mesh));
    const TetMesh after = mesh;
    mesh.rollback(outer);
    CHECK(mesh.bit_identical(before));
    mesh = after;
    return out;
}

// Two tets on the face (0,1,2) at radius 1 near z = 0, apexes a = 3 (below), b = 4.
MeshData bipyramid(double h) {
    MeshData d;
    d.points = {Vec3(1, 0, 0.02), Vec3(-0.5, 0.87, -0.03), Vec3(-0.5, -0.86, 0.01), Vec3(0.03, -0.02, -h),
                Vec3(-0.02, 0.01, h)};
    d.tets = {{0, 1, 2, 4}, {0, 2, 1, 3}};
    return d;
}

// The 10 tets of a fan triangulation of a 7-ring with apexes a = 0, b = 1
// (the right side of Figure 3.3); ring vertex i is 2+i.
MeshData fan_7(double h) {
    MeshData d;
    d.points = {Vec3(0.02, -0.01, -h), Vec3(-0.01, 0.02, h)};
    for (const Vec3& p : circle_ring({0, 50, 101, 155, 210, 258, 310}, {0.05, -0.03, 0.04, 0, -0.05, 0.02, -0.01}))
        d.points.push_back(p);
    for (int k = 1; k + 1 < 7; ++k) {
        d.tets.push_back({2, 2 + k, 2 + k + 1, 1});
        d.tets.push_back({2, 2 + k + 1, 2 + k, 0});
    }
    return d;
}

}  // namespace

TEST_CASE("2-3 flip", "[ops][face_removal]") {
    TetMesh mesh = TetMesh::from_data(bipyramid(0.3));
    TetId t;
    int f;
    REQUIRE(find_face(mesh, 0, 1, 2, 3, t, f));
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    SECTION("with multi-face removal enabled") {
        const OpOutcome out = check_face_removal(mesh, t, f, ctx, {}, false);
        CHECK(out.removed.size() == 2);
        CHECK(out.created.size() == 3);
        CHECK(mesh.find_edge_tet(3, 4) != kNone);
        CHECK(stats[OpKind::face_removal].successes == 1);
    }
    SECTION("with multi-face removal disabled") {
        FaceRemovalOptions opt;
        opt.multi_face = false;
        const OpOutcome out = check_face_removal(mesh, t, f, ctx, opt, false);
        CHECK(out.created.size() == 3);
    }
    SECTION("refused when flat tets would be created or 2-3 flips are off") {
        TetMesh tall = TetMesh::from_data(bipyramid(1.4));  // already good: the flip worsens it
        REQUIRE(find_face(tall, 0, 1, 2, 3, t, f));
        const TetMesh before = tall;
        CHECK_FALSE(remove_face(tall, t, f, ctx).changed);
        CHECK(tall.bit_identical(before));
        FaceRemovalOptions off;
        off.flip_23 = false;
        REQUIRE(find_face(mesh, 0, 1, 2, 3, t, f));
        CHECK_FALSE(remove_face(mesh, t, f, ctx, off).changed);
    }
    SECTION("refused across a region interface") {
        MeshData d = bipyramid(0.3);
        d.tet_labels = {1, 2};
        TetMesh two = TetMesh::from_data(d);
        REQUIRE(find_face(two, 0, 1, 2, 3, t, f));
        const TetMesh before = two;
        CHECK_FALSE(remove_face(two, t, f, ctx).changed);
        CHECK(two.bit_identical(before));
    }
    SECTION("refused when ab misses the face (an inverted tet), even without improvement") {
        MeshData d = bipyramid(0.3);
        d.points[3] = Vec3(2.5, 0.3, -0.3);
        TetMesh skew = TetMesh::from_data(d);
        REQUIRE(find_face(skew, 0, 1, 2, 3, t, f));
        const TetMesh before = skew;
        ctx.require_improvement = false;
        CHECK_FALSE(remove_face(skew, t, f, ctx).changed);
        CHECK(skew.bit_identical(before));
    }
}

TEST_CASE("multi-face removal restores the edge of a bad fan (Figure 3.3)", "[ops][face_removal]") {
    TetMesh mesh = TetMesh::from_data(fan_7(0.5));
    TetId t;
    int f;
    REQUIRE(find_face(mesh, 2, 4, 5, 0, t, f));  // the second fan triangle
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    const SandwichedFaces g = sandwiched_faces(mesh, t, f, ctx.quality);
    CHECK(g.faces.size() == 5);
    CHECK(optimal_face_set(g).quality == brute_face_set(g));
    const OpOutcome out = check_face_removal(mesh, t, f, ctx, {}, false);
    const size_t m = out.removed.size() / 2;
    CHECK(m >= 2);
    CHECK(out.created.size() == m + 2);
    CHECK(mesh.find_edge_tet(0, 1) != kNone);
    CHECK(stats[OpKind::multi_face_removal].successes == 1);

    SECTION("disabling multi-face removal leaves only the 2-3 flip") {
        TetMesh m2 = TetMesh::from_data(fan_7(0.5));
        REQUIRE(find_face(m2, 2, 4, 5, 0, t, f));
        FaceRemovalOptions opt;
        opt.multi_face = false;
        const OpOutcome o2 = remove_face(m2, t, f, ctx, opt);
        if (o2.changed) CHECK(o2.created.size() == 3);
        CHECK(check_mesh(m2).ok());
    }
}

TEST_CASE("multi-face DP equals brute force on random dual graphs", "[ops][face_removal]") {
    std::mt19937 rng(777);
    int checked = 0, valid = 0;
    for (int n = 1; n <= 11; ++n)
        for (int trial = 0; trial < 150; ++trial) {
            const bool cycle = trial % 3 == 2;
            const SandwichedFaces g = random_graph(rng, n, cycle, cycle || trial % 3 == 1);
            const FaceSetChoice c = optimal_face_set(g);
            const double brute = brute_face_set(g);
            CHECK(c.quality == brute);
            if (c.valid()) {
                ++valid;
                CHECK(c.faces.front() == 0);
                // The reported set achieves the reported value.
                SandwichedFaces sub = g;
                double v = std::numeric_limits<double>::infinity();
                for (int i : c.faces)
                    for (int e = 0; e < 3; ++e) {
                        const int j = g.faces[i].nbr[e];
                        if (j < 0 || std::find(c.faces.begin(), c.faces.end(), j) == c.faces.end())
                            v = std::min(v, g.faces[i].q[e]);
                    }
                CHECK(v == c.quality);
            }
            ++checked;
        }
    CHECK(checked == 11 * 150);
    CHECK(valid > 500);
}

TEST_CASE("multi-face removal around a vertex enclosed by sandwiched faces (a cycle)", "[ops][face_removal]") {
    // Octahedron split at an inner vertex c: the four faces (c, x_i, x_{i+1})
    // are sandwiched between the poles and their dual graph is a cycle.
    MeshData d;
    d.points = {Vec3(0, 0, -1), Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0),
                Vec3(0.25, -0.2, 0.05)};
    for (int i = 0; i < 4; ++i) {
        const int x = 2 + i, y = 2 + (i + 1) % 4;
        d.tets.push_back({6, x, y, 1});
        d.tets.push_back({6, y, x, 0});
    }
    TetMesh mesh = TetMesh::from_data(d);
    OpContext ctx;
    ctx.require_improvement = false;
    for (int i = 0; i < 4; ++i) {
        TetId t;
        int f;
        REQUIRE(find_face(mesh, 6, 2 + i, 2 + (i + 1) % 4, 0, t, f));
        const SandwichedFaces g = sandwiched_faces(mesh, t, f, ctx.quality);
        REQUIRE(g.faces.size() == 4);
        const FaceSetChoice c = optimal_face_set(g);
        CHECK(c.quality == brute_face_set(g));
        CHECK(c.faces.size() < 4);  // never all four: that would orphan c
    }
    TetId t;
    int f;
    REQUIRE(find_face(mesh, 6, 2, 3, 0, t, f));
    const Checkpoint cp = mesh.checkpoint();
    const OpOutcome out = remove_face(mesh, t, f, ctx);
    if (out.changed) {
        CHECK(check_mesh(mesh).ok());
        CHECK(total_volume(mesh) == Approx(4.0 / 3.0).epsilon(1e-12));
        CHECK(mesh.vertex_tet(6) != kNone);
    }
    mesh.rollback(cp);
}

TEST_CASE("multi-face DP equals brute force on corpus meshes", "[ops][face_removal]") {
    std::mt19937 rng(99);
    long compared = 0, multi = 0;
    for (const std::string& name : small_corpus()) {
        const TetMesh mesh = load_mesh(data_path(name));
        std::uniform_int_distribution<TetId> T(0, mesh.tet_capacity() - 1);
        for (int k = 0; k < 400; ++k) {
            const TetId t = T(rng);
            const int f = k % 4;
            if (mesh.is_boundary_face(t, f)) continue;
            const SandwichedFaces g = sandwiched_faces(mesh, t, f, QualityOptions{});
            if (g.faces.size() > 16) continue;
            CHECK(optimal_face_set(g).quality == brute_face_set(g));
            multi += g.faces.size() > 1;
            ++compared;
        }
    }
    CHECK(compared > 1000);
    CHECK(multi > 0);
}

TEST_CASE("2-2 flip on a flat boundary", "[ops][face_removal]") {
    // Rhombus p0 p1 p2 p3 in z = 0 split along its long diagonal p0 p2, with apex w.
    MeshData d;
    d.points = {Vec3(-1.5, 0, 0), Vec3(0, -1, 0), Vec3(1.5, 0, 0), Vec3(0, 1, 0), Vec3(0.1, 0.05, 1)};
    d.tets = {{0, 1, 2, 4}, {0, 2, 3, 4}};
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    SECTION("performed, with markers kept") {
        d.faces = {{{0, 1, 2}, 5}, {{0, 2, 3}, 5}};
        TetMesh mesh = TetMesh::from_data(d);
        TetId t;
        int f;
        REQUIRE(find_face(mesh, 0, 2, 4, 1, t, f));
        const OpOutcome out = check_face_removal(mesh, t, f, ctx, {}, true);
        CHECK(out.created.size() == 2);
        CHECK(mesh.find_edge_tet(0, 2) == kNone);
        CHECK(mesh.find_edge_tet(1, 3) != kNone);
        CHECK(stats[OpKind::flip_22].successes == 1);
        int marked = 0;
        for (const BFace& bf : boundary_faces(mesh)) marked += bf.marker == 5;
        CHECK(marked == 2);
    }
    SECTION("also with multi-face removal disabled") {
        TetMesh mesh = TetMesh::from_data(d);
        TetId t;
        int f;
        REQUIRE(find_face(mesh, 0, 2, 4, 1, t, f));
        FaceRemovalOptions opt;
        opt.multi_face = false;
        check_face_removal(mesh, t, f, ctx, opt, true);
    }
    SECTION("refused across a ridge, across different markers, or when disabled") {
        auto refused = [&](const MeshData& data, const FaceRemovalOptions& opt) {
            TetMesh mesh = TetMesh::from_data(data);
            TetId t;
            int f;
            REQUIRE(find_face(mesh, 0, 2, 4, 1, t, f));
            const TetMesh before = mesh;
            ctx.require_improvement = false;
            CHECK_FALSE(remove_face(mesh, t, f, ctx, opt).changed);
            CHECK(mesh.bit_identical(before));
        };
        MeshData bent = d;
        bent.points[3].z() = 0.05;  // the two boundary faces are no longer coplanar
        FaceRemovalOptions only_22;  // (a 2-3 flip creating a sliver under the ridge is valid here)
        only_22.flip_23 = false;
        refused(bent, only_22);
        MeshData marked = d;
        marked.faces = {{{0, 1, 2}, 1}, {{0, 2, 3}, 2}};
        refused(marked, {});
        FaceRemovalOptions off;
        off.flip_22 = false;
        refused(d, off);
    }
}

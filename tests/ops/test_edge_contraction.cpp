#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "passes/contraction_pass.hpp"
#include "ops/link_condition.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>

#include <algorithm>
#include <cmath>

using namespace remesh;

namespace {
double worst(const TetMesh& m, const QualityOptions& q) {
    double w = INFINITY;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) w = std::min(w, tet_quality(m, t, q));
    return w;
}
}  // namespace

TEST_CASE("link condition rejects an interior edge joining two boundary vertices", "[ops][contraction]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(1));
    // Kuhn cube: every tet contains the main diagonal (0,7), an interior edge between two corners.
    CHECK_FALSE(link_condition_holds(m, 0, 7));
    TetMesh m2 = TetMesh::from_data(test::kuhn_cube(2));
    // Centre vertex 13 and its neighbour 0 (corner): contraction keeps the mesh manifold.
    CHECK(link_condition_holds(m2, 13, 0));
}

TEST_CASE("contracting the interior vertex of a cube onto a corner keeps the mesh valid", "[ops][contraction]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    const TetMesh before = m;
    OpContext ctx;
    ctx.require_improvement = false;
    ContractionOptions opt;
    opt.smooth_merged_vertex = false;
    Checkpoint outer = m.checkpoint();
    OpOutcome o = contract_edge(m, 13, 0, opt, ctx);
    REQUIRE(o.changed);
    CHECK(!m.vertex_alive(13));  // the interior vertex is the one removed
    CHECK(m.vertex_alive(0));
    auto rep = check_mesh(m);
    INFO(rep.to_string());
    CHECK(rep.ok());
    CHECK(test::mesh_volume(m) == Approx(1.0).epsilon(1e-12));
    CHECK(m.num_tets() < before.num_tets());
    m.rollback(outer);
    CHECK(m.bit_identical(before));
}

TEST_CASE("corners and fixed vertices are never removed", "[ops][contraction]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    OpContext ctx;
    ctx.require_improvement = false;
    ContractionOptions opt;
    // Corner 0 with its segment neighbour 1 on the x axis: 1 may go into 0, never 0 into 1.
    m.set_fixed(1, true);
    CHECK_FALSE(contract_edge(m, 0, 1, opt, ctx).changed);
    m.set_fixed(1, false);
    OpOutcome o = contract_edge(m, 1, 0, opt, ctx);
    if (o.changed) {
        CHECK(m.vertex_alive(0));
        CHECK_FALSE(m.vertex_alive(1));
    }
    CHECK(check_mesh(m).ok());
    CHECK(test::mesh_volume(m) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("edge contraction pass improves bad meshes without changing the domain", "[ops][contraction]") {
    for (const char* name : {"rand1", "cube1k"}) {
        INFO(name);
        TetMesh m = load_mesh(test::data_path(std::string(name) + ".node"));
        const TetMesh input = m;
        const double vol = test::mesh_volume(m);
        OpStatistics stats;
        OpContext ctx;
        ctx.stats = &stats;
        const double w0 = worst(m, ctx.quality);
        Checkpoint outer = m.checkpoint();
        edge_contraction_pass(m, test::alive_tets(m), ContractionOptions{}, ctx);
        auto rep = check_mesh(m);
        INFO(rep.to_string());
        REQUIRE(rep.ok());
        CHECK(stats[OpKind::contraction].successes > 0);
        CHECK(worst(m, ctx.quality) >= w0);
        CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-12));
        // Boundary vertices stay on their planes (constrained mode).
        for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
            if (!m.vertex_alive(v)) continue;
            const auto& d = input.vertex_data(v);
            if (d.kind == VertexKind::facet)
                CHECK(std::abs(d.dir.dot(m.point(v) - input.point(v))) <= 1e-12);
            if (d.kind == VertexKind::corner) CHECK((m.point(v) - input.point(v)).norm() == 0.0);
        }
        m.rollback(outer);
        CHECK(m.bit_identical(input));
    }
}

TEST_CASE("quadric mode merges boundary vertices of one patch as far as their quadrics allow", "[ops][contraction]") {
    // A cube whose z = 1 face is bent by a small bump at one facet vertex:
    // the constrained mode may not remove that vertex (it is off every
    // plane its neighbours span), the quadric mode may, into a neighbour on
    // the same face, changing the volume by about the bump's.
    MeshData d = test::kuhn_cube(3);
    VertexId bump = kNone;
    for (size_t i = 0; i < d.points.size(); ++i) {
        const Vec3& p = d.points[i];
        if (std::abs(p.z() - 1.0) < 1e-12 && std::abs(p.x() - 1.0 / 3.0) < 1e-12 && std::abs(p.y() - 1.0 / 3.0) < 1e-12)
            bump = static_cast<VertexId>(i);
    }
    REQUIRE(bump != kNone);
    d.points[static_cast<size_t>(bump)].z() += 1e-3;
    const TetMesh input = TetMesh::from_data(d);
    const double vol = test::mesh_volume(input);
    std::vector<TetId> star;
    input.vertex_star(bump, star);
    std::vector<VertexId> face_neighbours;
    for (TetId t : star)
        for (VertexId w : input.tet(t))
            if (w != bump && input.vertex_data(w).kind != VertexKind::interior && std::abs(input.point(w).z() - 1.0) < 1e-12)
                face_neighbours.push_back(w);
    std::sort(face_neighbours.begin(), face_neighbours.end());
    face_neighbours.erase(std::unique(face_neighbours.begin(), face_neighbours.end()), face_neighbours.end());
    REQUIRE(!face_neighbours.empty());
    // The bump's cone: the area its boundary faces cover of z = 1, times its height / 3.
    double area = 0.0;
    for (TetId t : star)
        for (int f = 0; f < 4; ++f)
            if (f != input.local_index(t, bump) && input.is_boundary_face(t, f)) {
                const auto v = input.face_vertices(t, f);
                const Vec3 a = input.point(v[1]) - input.point(v[0]), b = input.point(v[2]) - input.point(v[0]);
                area += 0.5 * std::abs(a.x() * b.y() - a.y() * b.x());
            }
    const double cone = area * 1e-3 / 3.0;
    OpContext ctx;
    ctx.require_improvement = false;
    ContractionOptions constrained;
    constrained.smooth_merged_vertex = false;
    ContractionOptions quadric = constrained;
    quadric.smoothing.boundary = BoundaryMode::quadric;
    int merged = 0;
    for (VertexId s : face_neighbours) {
        TetMesh m = input;
        CHECK_FALSE(contract_edge_onto(m, s, bump, constrained, ctx).changed);
        const Checkpoint cp = m.checkpoint();
        if (!contract_edge_onto(m, s, bump, quadric, ctx).changed) continue;
        ++merged;
        CHECK_FALSE(m.vertex_alive(bump));
        const auto rep = check_mesh(m);
        INFO(rep.to_string());
        CHECK(rep.ok());
        const double change = std::abs(test::mesh_volume(m) - vol);
        CHECK(change > 1e-9);  // the surface moved ...
        CHECK(change == Approx(cone).epsilon(1e-9));  // ... by the bump's cone, whichever neighbour keeps it
        m.rollback(cp);
        CHECK(m.bit_identical(input));
    }
    CHECK(merged > 0);

    // Across a fold the merged quadric forbids it: a cube corner never goes
    // into its neighbour along an edge, in any mode.
    TetMesh cube = TetMesh::from_data(test::kuhn_cube(2));
    CHECK(cube.vertex_data(0).kind == VertexKind::corner);
    for (VertexId s = 0; s < cube.vertex_capacity(); ++s)
        if (s != 0 && cube.find_edge_tet(0, s) != kNone && cube.vertex_data(s).kind != VertexKind::interior)
            CHECK_FALSE(contract_edge_onto(cube, s, 0, quadric, ctx).changed);
}

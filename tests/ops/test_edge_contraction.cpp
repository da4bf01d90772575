#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "passes/contraction_pass.hpp"
#include "ops/link_condition.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>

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

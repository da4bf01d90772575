// build_transfer_maps, identity_transfer and Numbering (src/dynamic/
// transfer_maps.hpp) on single operations: kept tets and unmoved vertices map
// 1:1, rows sum to one, the vertex map reproduces linear fields and the tet
// map conserves volume where the domain is kept.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"
#include "support/transfer_checks.hpp"

#include "dynamic/remeshed_region.hpp"
#include "dynamic/transfer_maps.hpp"
#include "ops/face_removal.hpp"

#include <remesh/boundary.hpp>

#include <cmath>

using namespace remesh;

namespace {

struct Step {
    TetMesh mesh;
    MeshData before;
    Numbering old_numbering, new_numbering;
    TransferMaps maps;
};

// Applies `change` to a jittered Kuhn cube inside a checkpoint and builds the maps.
template <class Change>
Step mapped_step(Change&& change) {
    Step s{TetMesh::from_data(test::jittered_kuhn_cube(3, 9)), {}, {}, {}, {}};
    classify_boundary(s.mesh);
    s.before = s.mesh.to_data();
    s.old_numbering = Numbering::of(s.mesh);
    const Checkpoint cp = s.mesh.checkpoint();
    REQUIRE(change(s.mesh));
    const RemeshedRegion region = find_remeshed_region(s.mesh, s.mesh.changes_since(cp));
    s.mesh.commit(cp);
    s.new_numbering = Numbering::of(s.mesh);
    build_transfer_maps(s.mesh, region, s.old_numbering, s.new_numbering, s.maps);
    return s;
}

double linear(const Vec3& p) { return 1.5 + 2.0 * p.x() - 0.5 * p.y() + 3.0 * p.z(); }

// The vertex map applied to a linear field sampled at the old positions.
void require_linear_fields_reproduced(const Step& s) {
    const MeshData now = s.mesh.to_data();
    REQUIRE(s.maps.vertex_offsets.size() == now.points.size() + 1);
    for (size_t j = 0; j < now.points.size(); ++j) {
        double f = 0.0;
        for (int e = s.maps.vertex_offsets[j]; e < s.maps.vertex_offsets[j + 1]; ++e)
            f += s.maps.vertex_weights[e] * linear(s.before.points[s.maps.vertex_sources[e]]);
        REQUIRE(f == Approx(linear(now.points[j])).epsilon(1e-10));
    }
}

double tet_volume(const MeshData& d, std::int32_t t) {
    const auto& v = d.tets[t];
    return signed_volume(d.points[v[0]], d.points[v[1]], d.points[v[2]], d.points[v[3]]);
}

}  // namespace

TEST_CASE("Numbering::of is the numbering to_data produces", "[dynamic][transfer]") {
    TetMesh m = TetMesh::from_data(test::jittered_kuhn_cube(2, 1));
    const MeshData d = m.to_data();
    const Numbering n = Numbering::of(m);
    CHECK(n.tets == static_cast<int>(d.tets.size()));
    CHECK(n.vertices == static_cast<int>(d.points.size()));
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (n.vertex_index[v] >= 0) CHECK(d.points[n.vertex_index[v]] == m.point(v));
}

TEST_CASE("identity_transfer maps every tet and vertex to itself", "[dynamic][transfer]") {
    const TransferMaps t = identity_transfer(5, 3);
    CHECK(t.identity);
    REQUIRE(t.tet_offsets.size() == 6);
    REQUIRE(t.vertex_offsets.size() == 4);
    for (int j = 0; j < 5; ++j) CHECK((t.tet_offsets[j + 1] - t.tet_offsets[j] == 1 && t.tet_sources[t.tet_offsets[j]] == j));
    for (int j = 0; j < 3; ++j) CHECK((t.vertex_offsets[j + 1] - t.vertex_offsets[j] == 1 && t.vertex_sources[t.vertex_offsets[j]] == j));
}

TEST_CASE("transfer maps of a moved vertex: linear fields reproduced, volume conserved", "[dynamic][transfer]") {
    const Step s = mapped_step([](TetMesh& m) {
        for (VertexId v = 0; v < m.vertex_capacity(); ++v)
            if (m.vertex_alive(v) && !m.is_boundary_vertex(v)) {
                m.move_vertex(v, m.point(v) + Vec3(0.01, -0.02, 0.015));
                return true;
            }
        return false;
    });
    CHECK_FALSE(s.maps.identity);
    test::require_rows_sum_to_one(s.maps.vertex_offsets, s.maps.vertex_weights);
    test::require_rows_sum_to_one(s.maps.tet_offsets, s.maps.tet_weights);
    require_linear_fields_reproduced(s);
    // Unmoved vertices map 1:1 (weight 1 on their own old index).
    long one_to_one = 0;
    for (size_t j = 0; j + 1 < s.maps.vertex_offsets.size(); ++j)
        one_to_one += s.maps.vertex_offsets[j + 1] - s.maps.vertex_offsets[j] == 1;
    CHECK(one_to_one == static_cast<long>(s.before.points.size()) - 1);
}

TEST_CASE("transfer maps of a flip: kept tets 1:1, overlaps conserve volume", "[dynamic][transfer]") {
    const Step s = mapped_step([](TetMesh& m) {
        OpContext ctx;
        ctx.require_improvement = false;
        for (TetId t : test::alive_tets(m))
            for (int f = 0; f < 4; ++f)
                if (!m.is_boundary_face(t, f) && remove_face(m, t, f, ctx).changed) return true;
        return false;
    });
    test::require_rows_sum_to_one(s.maps.tet_offsets, s.maps.tet_weights);
    test::require_rows_sum_to_one(s.maps.vertex_offsets, s.maps.vertex_weights);
    require_linear_fields_reproduced(s);
    // Σ_j w_ji |T'_j| over the new tets = |T_i| for every old tet: overlaps
    // partition the old volume exactly where the domain is kept.
    const MeshData now = s.mesh.to_data();
    std::vector<double> mapped(s.before.tets.size(), 0.0);
    long kept = 0;
    for (size_t j = 0; j + 1 < s.maps.tet_offsets.size(); ++j) {
        kept += s.maps.tet_offsets[j + 1] - s.maps.tet_offsets[j] == 1;
        for (int e = s.maps.tet_offsets[j]; e < s.maps.tet_offsets[j + 1]; ++e)
            mapped[s.maps.tet_sources[e]] += s.maps.tet_weights[e] * tet_volume(now, static_cast<std::int32_t>(j));
    }
    for (size_t i = 0; i < mapped.size(); ++i) REQUIRE(mapped[i] == Approx(tet_volume(s.before, static_cast<std::int32_t>(i))).epsilon(1e-9));
    // Only the flip's new tets draw on several old tets: most rows are 1:1.
    CHECK(kept > static_cast<long>(now.tets.size()) * 9 / 10);
    CHECK(kept < static_cast<long>(now.tets.size()));
}

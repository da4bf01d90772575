#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/predicates.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <random>

using namespace remesh;

namespace {

// Two tets sharing face (0,1,2) with apexes 3 (below) and 4 (above).
MeshData two_tets() {
    MeshData d;
    d.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.3, 0.3, -1), Vec3(0.3, 0.3, 1)};
    d.tets = {{0, 1, 2, 4}, {0, 2, 1, 3}};
    return d;
}

}  // namespace

TEST_CASE("from_data builds a consistent mesh and reorients negative tets", "[core][tet_mesh]") {
    MeshData d = test::kuhn_cube(3);
    std::swap(d.tets[5][0], d.tets[5][1]);  // list one tet inverted
    BuildReport rep;
    TetMesh m = TetMesh::from_data(d, &rep);
    CHECK(rep.reoriented_tets == 1);
    CHECK(m.num_tets() == 162);
    CHECK(m.num_vertices() == 64);
    auto check = check_mesh(m);
    INFO(check.to_string());
    CHECK(check.ok());
    CHECK(test::mesh_volume(m) == Approx(1.0).epsilon(1e-12));
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        const auto& v = m.tet(t);
        CHECK(orient3d(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) > 0);
    }
}

TEST_CASE("from_data rejects invalid meshes naming the elements", "[core][tet_mesh]") {
    SECTION("degenerate tet") {
        MeshData d = two_tets();
        d.points.push_back(Vec3(0.5, 0.5, 0));
        d.tets.push_back({0, 1, 2, 5});
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("tet 2") && Catch::Contains("degenerate"));
    }
    SECTION("fold") {
        MeshData d = two_tets();
        d.points[3] = Vec3(0.2, 0.2, 0.5);  // both apexes above the shared face
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("fold"));
    }
    SECTION("duplicate tet") {
        MeshData d = two_tets();
        d.tets.push_back({1, 0, 2, 4});
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("duplicate") || Catch::Contains("shared by"));
    }
    SECTION("face shared by three tets") {
        MeshData d = two_tets();
        d.points.push_back(Vec3(0.2, 0.2, 2));
        d.tets.push_back({0, 1, 2, 5});
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("shared by 3 tets"));
    }
    SECTION("bad index") {
        MeshData d = two_tets();
        d.tets[1][2] = 17;
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("tet 1") && Catch::Contains("out-of-range"));
    }
    SECTION("non-finite coordinate") {
        MeshData d = two_tets();
        d.points[2].y() = std::numeric_limits<double>::quiet_NaN();
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("vertex 2"));
    }
    SECTION("pinched vertex: two tets touching at one vertex") {
        MeshData d;
        d.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1),
                    Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)};
        d.tets = {{0, 1, 2, 3}, {0, 4, 5, 6}};
        REQUIRE_THROWS_WITH(TetMesh::from_data(d), Catch::Contains("non-manifold vertex 0"));
    }
    SECTION("empty") {
        MeshData d;
        REQUIRE_THROWS_AS(TetMesh::from_data(d), InvalidMeshError);
    }
}

TEST_CASE("edge rings are ordered and boundary-aware", "[core][tet_mesh]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(3));
    std::vector<VertexId> nbrs;
    EdgeRing ring;
    long interior = 0, boundary = 0;
    for (VertexId a = 0; a < m.vertex_capacity(); ++a) {
        m.vertex_neighbors(a, nbrs);
        for (VertexId b : nbrs) {
            REQUIRE(m.edge_ring(a, b, ring));
            REQUIRE(ring.ring.size() == ring.tets.size() + (ring.boundary ? 1 : 0));
            for (size_t i = 0; i < ring.tets.size(); ++i) {
                const VertexId c = ring.ring[i], d = ring.ring[(i + 1) % ring.ring.size()];
                const auto& tv = m.tet(ring.tets[i]);
                // The tet really is (a, b, c, d) and positively oriented in that order.
                for (VertexId x : {a, b, c, d}) REQUIRE(std::count(tv.begin(), tv.end(), x) == 1);
                REQUIRE(orient3d(m.point(a), m.point(b), m.point(c), m.point(d)) > 0);
            }
            // An edge is on the boundary iff both endpoints are and its ring is open.
            if (ring.boundary) {
                ++boundary;
                CHECK(m.is_boundary_vertex(a));
                CHECK(m.is_boundary_vertex(b));
            } else {
                ++interior;
            }
        }
    }
    CHECK(interior > 0);
    CHECK(boundary > 0);
    CHECK_FALSE(m.edge_ring(0, 63, ring));  // opposite cube corners: not an edge
}

TEST_CASE("replace_tets performs a 2-3 flip and rollback restores the mesh bit for bit", "[core][journal]") {
    TetMesh m = TetMesh::from_data(two_tets());
    const TetMesh before = m;
    const double vol = test::mesh_volume(m);
    Checkpoint cp = m.checkpoint();
    // 2-3 flip: new edge (3,4) through face (0,1,2).
    std::vector<TetVertices> created = {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}};
    for (auto& t : created)
        if (orient3d(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) < 0) std::swap(t[0], t[1]);
    std::vector<TetId> ids;
    m.replace_tets({0, 1}, created, &ids);
    CHECK(ids.size() == 3);
    CHECK(m.num_tets() == 3);
    auto rep = check_mesh(m);
    INFO(rep.to_string());
    CHECK(rep.ok());
    CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-12));
    EdgeRing ring;
    CHECK(m.edge_ring(3, 4, ring));
    CHECK(ring.tets.size() == 3);
    CHECK_FALSE(ring.boundary);
    m.rollback(cp);
    CHECK(m.bit_identical(before));
    CHECK(m.journal_depth() == 0);
    CHECK(m.journal_size() == 0);
}

TEST_CASE("nested checkpoints roll back independently", "[core][journal]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    const TetMesh start = m;
    Checkpoint outer = m.checkpoint();
    // Move an interior vertex (the cube centre, id 13) a little.
    m.move_vertex(13, m.point(13) + Vec3(0.01, 0.02, -0.01));
    const TetMesh after_move = m;
    Checkpoint inner = m.checkpoint();
    VertexId extra = m.add_vertex(Vec3(5, 5, 5));
    m.set_fixed(extra, true);
    m.remove_vertex(extra);
    m.set_fixed(0, true);
    m.rollback(inner);
    CHECK(m.bit_identical(after_move));
    CHECK(m.journal_depth() == 1);
    m.rollback(outer);
    CHECK(m.bit_identical(start));
}

TEST_CASE("committed changes stay and their slots are reused", "[core][journal]") {
    TetMesh m = TetMesh::from_data(two_tets());
    Checkpoint cp = m.checkpoint();
    std::vector<TetVertices> created = {{0, 1, 3, 4}, {1, 2, 3, 4}, {2, 0, 3, 4}};
    for (auto& t : created)
        if (orient3d(m.point(t[0]), m.point(t[1]), m.point(t[2]), m.point(t[3])) < 0) std::swap(t[0], t[1]);
    std::vector<TetId> ids;
    m.replace_tets({0, 1}, created, &ids);
    m.commit(cp);
    CHECK(m.journal_size() == 0);
    CHECK(m.num_tets() == 3);
    CHECK(m.tet_capacity() == 3);  // two slots reused, one appended
    std::sort(ids.begin(), ids.end());
    CHECK(ids == std::vector<TetId>{0, 1, 2});
    CHECK(check_mesh(m).ok());
}

TEST_CASE("replace_tets refuses new tets that do not fill the cavity", "[core][tet_mesh]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    const TetMesh before = m;
    std::vector<TetVertices> just_one = {m.tet(0)};
    CHECK_THROWS_AS(m.replace_tets({0, 1}, just_one), std::logic_error);
    CHECK(m.bit_identical(before));
}

TEST_CASE("to_data compacts and round-trips through from_data", "[core][tet_mesh]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    MeshData d = m.to_data();
    TetMesh m2 = TetMesh::from_data(d);
    CHECK(m2.num_tets() == m.num_tets());
    CHECK(m2.num_vertices() == m.num_vertices());
    CHECK(test::mesh_volume(m2) == Approx(test::mesh_volume(m)).epsilon(1e-14));
}

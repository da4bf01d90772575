// The structured Kuhn grids of mesh_generators.hpp.
#include <catch2/catch.hpp>

#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_generators.hpp>
#include <remesh/predicates.hpp>
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

using namespace remesh;

TEST_CASE("box_mesh: a conforming, positively oriented Kuhn grid filling the box", "[core][generators]") {
    const Vec3 lo(-1, 0, 2), hi(1, 3, 2.5);
    const MeshData d = box_mesh({2, 3, 4}, lo, hi);
    CHECK(d.points.size() == 3u * 4u * 5u);
    CHECK(d.tets.size() == 6u * 2u * 3u * 4u);
    double volume = 0.0;
    for (const TetVertices& t : d.tets) {
        CHECK(orient3d(d.points[t[0]], d.points[t[1]], d.points[t[2]], d.points[t[3]]) > 0);
        volume += signed_volume(d.points[t[0]], d.points[t[1]], d.points[t[2]], d.points[t[3]]);
    }
    CHECK(volume == Approx(2.0 * 3.0 * 0.5));
    const TetMesh m = TetMesh::from_data(d);
    CHECK(check_mesh(m).ok());
    CHECK(d.points.front() == lo);
    CHECK(d.points.back() == hi);
}

TEST_CASE("kuhn_grid_mesh rejects empty grids and degenerate positions", "[core][generators]") {
    CHECK_THROWS_AS(box_mesh({0, 1, 1}), OptionError);
    CHECK_THROWS_AS(box_mesh({1, 1, 1}, Vec3(0, 0, 0), Vec3(1, 0, 1)), OptionError);
    // Every grid point on one plane: every tet is flat.
    CHECK_THROWS_AS(kuhn_grid_mesh({1, 1, 1}, [](int i, int j, int) { return Vec3(i, j, 0); }), InvalidMeshError);
}

// seeded_renumbering (src/schedule/seeded_renumbering.hpp): the same mesh up
// to the numbering — geometry, connectivity, orientation, vertex data, labels
// and markers — and the same permutation for the same seed.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "schedule/seeded_renumbering.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/predicates.hpp>

#include <algorithm>
#include <map>
#include <tuple>

using namespace remesh;

namespace {

using Point = std::tuple<double, double, double>;
Point key(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

// Each tet as its sorted corner positions, with its label; sorted.
std::vector<std::pair<std::array<Point, 4>, int>> tets_by_position(const TetMesh& m) {
    std::vector<std::pair<std::array<Point, 4>, int>> out;
    for (TetId t : test::alive_tets(m)) {
        std::array<Point, 4> a;
        for (int i = 0; i < 4; ++i) a[i] = key(m.point(m.tet(t)[i]));
        std::sort(a.begin(), a.end());
        out.push_back({a, m.tet_label(t)});
    }
    std::sort(out.begin(), out.end());
    return out;
}

// Vertex data by position: kind, fixed flag, home.
std::map<Point, std::tuple<int, bool, Point>> vertex_data_by_position(const TetMesh& m) {
    std::map<Point, std::tuple<int, bool, Point>> out;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v)) {
            const VertexData& d = m.vertex_data(v);
            out[key(m.point(v))] = {static_cast<int>(d.kind), d.fixed, key(d.home)};
        }
    return out;
}

// Boundary faces as sorted corner positions with their marker.
std::vector<std::pair<std::array<Point, 3>, int>> boundary_faces(const TetMesh& m) {
    std::vector<std::pair<std::array<Point, 3>, int>> out;
    for (TetId t : test::alive_tets(m))
        for (int f = 0; f < 4; ++f)
            if (m.is_boundary_face(t, f)) {
                const auto fv = m.face_vertices(t, f);
                std::array<Point, 3> a{key(m.point(fv[0])), key(m.point(fv[1])), key(m.point(fv[2]))};
                std::sort(a.begin(), a.end());
                out.push_back({a, m.face_marker(t, f)});
            }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

TEST_CASE("seeded renumbering: the same mesh up to the numbering", "[schedule][renumbering]") {
    TetMesh m = load_mesh(test::data_path("lshape_delaunay.node"));
    classify_boundary(m);
    m.set_fixed(0, true);
    const TetMesh r = seeded_renumbering(m, 42, 1);
    REQUIRE(check_mesh(r).ok());
    CHECK(r.num_tets() == m.num_tets());
    CHECK(r.num_vertices() == m.num_vertices());
    CHECK(tets_by_position(r) == tets_by_position(m));
    CHECK(vertex_data_by_position(r) == vertex_data_by_position(m));
    CHECK(boundary_faces(r) == boundary_faces(m));
    for (TetId t : test::alive_tets(r)) {
        const TetVertices& v = r.tet(t);
        REQUIRE(orient3d(r.point(v[0]), r.point(v[1]), r.point(v[2]), r.point(v[3])) > 0);
    }
    // A permutation really happened: the handles differ.
    long moved = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) moved += r.point(v) != m.point(v);
    CHECK(moved > m.num_vertices() / 2);
}

TEST_CASE("seeded renumbering: a seed is one permutation, for any thread count", "[schedule][renumbering]") {
    TetMesh m = TetMesh::from_data(test::jittered_kuhn_cube(4, 3));
    classify_boundary(m);
    const TetMesh a = seeded_renumbering(m, 7, 1);
    CHECK(seeded_renumbering(m, 7, 1).bit_identical(a));
    CHECK(seeded_renumbering(m, 7, 2).bit_identical(a));
    CHECK_FALSE(seeded_renumbering(m, 8, 1).bit_identical(a));
}

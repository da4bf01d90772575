#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>

#include <cmath>

using namespace remesh;

namespace {
int count_kind(const TetMesh& m, VertexKind k) {
    int n = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) n += m.vertex_alive(v) && m.vertex_data(v).kind == k;
    return n;
}
}  // namespace

TEST_CASE("cube vertices are classified facet / segment / corner", "[core][boundary]") {
    const int n = 4;
    TetMesh m = TetMesh::from_data(test::kuhn_cube(n));
    CHECK(count_kind(m, VertexKind::corner) == 8);
    CHECK(count_kind(m, VertexKind::segment) == 12 * (n - 1));
    CHECK(count_kind(m, VertexKind::facet) == 6 * (n - 1) * (n - 1));
    CHECK(count_kind(m, VertexKind::interior) == (n - 1) * (n - 1) * (n - 1));
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const auto& d = m.vertex_data(v);
        const Vec3& p = m.point(v);
        if (d.kind == VertexKind::facet) {
            // The plane normal is an axis; the vertex lies on that face of the cube.
            const int axis = std::abs(d.dir.x()) > 0.5 ? 0 : std::abs(d.dir.y()) > 0.5 ? 1 : 2;
            CHECK(std::abs(d.dir[axis]) == Approx(1.0));
            CHECK((p[axis] == 0.0 || p[axis] == 1.0));
            CHECK(d.quadric(p) == Approx(0.0).margin(1e-24));
        }
        if (d.kind == VertexKind::segment) {
            const int axis = std::abs(d.dir.x()) > 0.5 ? 0 : std::abs(d.dir.y()) > 0.5 ? 1 : 2;
            CHECK(std::abs(d.dir[axis]) == Approx(1.0));
            // The two other coordinates are at cube extremes.
            for (int k = 0; k < 3; ++k)
                if (k != axis) CHECK((p[k] == 0.0 || p[k] == 1.0));
        }
    }
}

TEST_CASE("a marker border on a flat face becomes a segment", "[core][boundary]") {
    const int n = 4;
    MeshData d = test::kuhn_cube(n);
    // Mark the z=0 face: x < 0.5 gets marker 1, x > 0.5 gets marker 2.
    TetMesh plain = TetMesh::from_data(d);
    MeshData full = plain.to_data();
    for (TetId t = 0; t < plain.tet_capacity(); ++t)
        for (int f = 0; f < 4; ++f)
            if (plain.is_boundary_face(t, f)) {
                auto fv = plain.face_vertices(t, f);
                bool bottom = true;
                double cx = 0;
                for (VertexId v : fv) {
                    bottom &= plain.point(v).z() == 0.0;
                    cx += plain.point(v).x() / 3;
                }
                if (bottom) d.faces.push_back({fv, cx < 0.5 ? 1 : 2});
            }
    TetMesh m = TetMesh::from_data(d);
    // Vertices on the line x = 0.5, z = 0 strictly inside the face are segments now.
    int on_border = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const Vec3& p = m.point(v);
        if (p.z() == 0.0 && p.x() == 0.5 && p.y() > 0 && p.y() < 1) {
            ++on_border;
            CHECK(m.vertex_data(v).kind == VertexKind::segment);
            CHECK(std::abs(m.vertex_data(v).dir.y()) == Approx(1.0));
            CHECK(plain.vertex_data(v).kind == VertexKind::facet);
        }
    }
    CHECK(on_border == n - 1);
    CHECK(check_mesh(m).ok());
}

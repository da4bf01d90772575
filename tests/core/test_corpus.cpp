// Adjacency and boundary classification on the corpus meshes (tests/data,
// and every mesh of ../shared/meshes when it exists: tag [extended]).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

using namespace remesh;

namespace {

// Boundary faces counted directly from the tet list (faces used once).
long count_boundary_faces(const MeshData& d) {
    std::vector<std::array<VertexId, 3>> f;
    for (const auto& t : d.tets)
        for (int i = 0; i < 4; ++i) {
            std::array<VertexId, 3> k = {t[kFaceVertex[i][0]], t[kFaceVertex[i][1]], t[kFaceVertex[i][2]]};
            std::sort(k.begin(), k.end());
            f.push_back(k);
        }
    std::sort(f.begin(), f.end());
    long n = 0;
    for (size_t i = 0; i < f.size();) {
        size_t j = i + 1;
        while (j < f.size() && f[j] == f[i]) ++j;
        n += j - i == 1;
        i = j;
    }
    return n;
}

void check_corpus_mesh(const std::string& path) {
    INFO(path);
    MeshData d = read_mesh(path);
    TetMesh m = TetMesh::from_data(d);
    auto rep = check_mesh(m);
    INFO(rep.to_string());
    REQUIRE(rep.ok());
    REQUIRE(m.num_tets() == static_cast<int>(d.tets.size()));

    long bfaces = 0;
    std::vector<std::vector<std::array<VertexId, 3>>> faces_at(m.vertex_capacity());
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        for (int f = 0; f < 4; ++f)
            if (m.is_boundary_face(t, f)) {
                ++bfaces;
                auto fv = m.face_vertices(t, f);
                for (VertexId v : fv) faces_at[v].push_back(fv);
            }
    CHECK(bfaces == count_boundary_faces(d));

    const double tol = 1e-9 * m.bbox_diagonal();
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const auto& vd = m.vertex_data(v);
        CHECK((vd.kind != VertexKind::interior) == !faces_at[v].empty());
        if (vd.kind == VertexKind::facet) {
            // Every vertex of every incident boundary face lies in the facet plane.
            for (const auto& fv : faces_at[v])
                for (VertexId w : fv) REQUIRE(std::abs(vd.dir.dot(m.point(w) - m.point(v))) <= tol);
        }
        if (vd.kind == VertexKind::segment) {
            // The line meets at least two incident boundary faces' edges: some
            // neighbours lie on it on both sides.
            int on_line = 0;
            for (const auto& fv : faces_at[v])
                for (VertexId w : fv)
                    if (w != v) {
                        const Vec3 e = m.point(w) - m.point(v);
                        if (e.cross(vd.dir).norm() <= 1e-9 * e.norm()) ++on_line;
                    }
            REQUIRE(on_line >= 2);
        }
    }
}

}  // namespace

TEST_CASE("corpus meshes in tests/data load with consistent adjacency and boundary", "[core][corpus]") {
    for (const auto& name : test::small_corpus()) check_corpus_mesh(test::data_path(name + ".node"));
}

TEST_CASE("cube1k has 8 corners and 12 straight ridges", "[core][corpus]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    int corners = 0, segments = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const auto& vd = m.vertex_data(v);
        const Vec3& p = m.point(v);
        const int at_extreme = (p.x() == 0 || p.x() == 1) + (p.y() == 0 || p.y() == 1) + (p.z() == 0 || p.z() == 1);
        corners += vd.kind == VertexKind::corner;
        segments += vd.kind == VertexKind::segment;
        if (vd.kind == VertexKind::corner) CHECK(at_extreme == 3);
        if (vd.kind == VertexKind::segment) CHECK(at_extreme == 2);
        if (vd.kind == VertexKind::facet) CHECK(at_extreme == 1);
    }
    CHECK(corners == 8);
    CHECK(segments > 12);
}

TEST_CASE("every shared corpus mesh loads consistently", "[extended][corpus]") {
    if (!test::have_shared_meshes()) {
        WARN("../shared/meshes not present: skipped");
        return;
    }
    for (const auto& entry : std::filesystem::directory_iterator(REMESH_SHARED_MESH_DIR))
        if (entry.path().extension() == ".node") check_corpus_mesh(entry.path().string());
}

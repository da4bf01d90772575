#pragma once
// Checks shared by the topological operation tests: volume, boundary surface
// as a point set, worst quality, small hand-built configurations.
#include <remesh/mesh_check.hpp>
#include <remesh/predicates.hpp>
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace remesh::test {

inline double total_volume(const TetMesh& m) {
    double v = 0;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) v += m.volume(t);
    return v;
}

inline double worst_quality(const TetMesh& m, const QualityOptions& q = {}) {
    double w = std::numeric_limits<double>::infinity();
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) {
            const auto& v = m.tet(t);
            w = std::min(w, tet_quality(q, m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])));
        }
    return w;
}

/// A boundary face: sorted vertex ids, outward-oriented ids, marker.
struct BFace {
    std::array<VertexId, 3> key;
    std::array<VertexId, 3> oriented;
    int marker;
    bool operator<(const BFace& o) const { return key < o.key; }
};

inline std::vector<BFace> boundary_faces(const TetMesh& m) {
    std::vector<BFace> out;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    const auto fv = m.face_vertices(t, f);
                    auto k = fv;
                    std::sort(k.begin(), k.end());
                    out.push_back({k, fv, m.face_marker(t, f)});
                }
    std::sort(out.begin(), out.end());
    return out;
}

/// True if the boundary faces are the same triples with the same markers.
inline bool same_boundary_faces(const TetMesh& x, const TetMesh& y) {
    const auto a = boundary_faces(x), b = boundary_faces(y);
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].key != b[i].key || a[i].marker != b[i].marker) return false;
    return true;
}

inline Vec3 face_normal(const TetMesh& m, const BFace& f) {
    const Vec3 &p = m.point(f.oriented[0]), &q = m.point(f.oriented[1]), &r = m.point(f.oriented[2]);
    return (q - p).cross(r - p);
}

/// Boundary planes of `before` (exactly coplanar boundary faces with the same
/// outward side and marker form one group) and their areas; every boundary
/// face of `after` must lie exactly in one group's plane with the same
/// outward side and marker, and each group's total area must be unchanged
/// (relative 1e-12). Vertices are shared (same handles, same positions).
inline bool same_boundary_point_set(const TetMesh& before, const TetMesh& after) {
    struct Group {
        BFace rep;
        int marker;
        double area_before = 0, area_after = 0;
    };
    std::vector<Group> groups;
    auto in_group = [&before](const TetMesh& m, const Group& g, const BFace& f) {
        if (g.marker != f.marker) return false;
        for (VertexId v : f.oriented)
            if (orient3d(before.point(g.rep.oriented[0]), before.point(g.rep.oriented[1]),
                         before.point(g.rep.oriented[2]), m.point(v)) != 0)
                return false;
        return face_normal(before, g.rep).dot(face_normal(m, f)) > 0;
    };
    for (const BFace& f : boundary_faces(before)) {
        const double area = 0.5 * face_normal(before, f).norm();
        auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return in_group(before, g, f); });
        if (it == groups.end()) groups.push_back({f, f.marker, area, 0});
        else it->area_before += area;
    }
    for (const BFace& f : boundary_faces(after)) {
        auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return in_group(after, g, f); });
        if (it == groups.end()) return false;
        it->area_after += 0.5 * face_normal(after, f).norm();
    }
    for (const Group& g : groups)
        if (std::abs(g.area_after - g.area_before) > 1e-12 * std::max(1.0, g.area_before)) return false;
    return true;
}

/// A mesh of the m tets (a, b, r_i, r_{i+1}) around edge ab (a = vertex 0,
/// b = vertex 1, r_i = vertex 2+i); closed: the ring wraps around (interior
/// edge), open: m+1 ring points (boundary edge).
inline MeshData ring_mesh(const Vec3& a, const Vec3& b, const std::vector<Vec3>& ring, bool closed) {
    MeshData d;
    d.points = {a, b};
    d.points.insert(d.points.end(), ring.begin(), ring.end());
    const int n = static_cast<int>(ring.size());
    const int m = closed ? n : n - 1;
    for (int i = 0; i < m; ++i) d.tets.push_back({0, 1, 2 + i, 2 + (i + 1) % n});
    return d;
}

/// Ring points at the given angles (degrees) on a circle of radius 1 in z = 0,
/// with optional heights.
inline std::vector<Vec3> circle_ring(const std::vector<double>& degrees, const std::vector<double>& z = {}) {
    std::vector<Vec3> r;
    for (size_t i = 0; i < degrees.size(); ++i) {
        const double t = degrees[i] * 3.14159265358979323846 / 180.0;
        r.emplace_back(std::cos(t), std::sin(t), z.empty() ? 0.0 : z[i]);
    }
    return r;
}

}  // namespace remesh::test

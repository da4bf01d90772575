#include "dynamic/quality_bound.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>

namespace remesh {

bool QualityBound::bad(const TetMesh& mesh, TetId t) const {
    const TetVertices& v = mesh.tet(t);
    if (!positively_oriented(mesh, v)) return true;
    return bad_shape({mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])});
}

bool QualityBound::bad(const std::array<Vec3, 4>& p) const {
    if (orient3d(p[0], p[1], p[2], p[3]) <= 0) return true;
    return bad_shape(p);
}

bool QualityBound::bad_shape(const std::array<Vec3, 4>& p) const {
    if (min_quality > 0.0) return tet_quality(quality, p[0], p[1], p[2], p[3]) < min_quality;
    const auto a = dihedral_angles(quality, p[0], p[1], p[2], p[3]);
    const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
    return *lo < min_angle || *hi > max_angle;
}

std::vector<TetId> QualityBound::bad_tets(const TetMesh& mesh, const std::vector<TetId>& tets) const {
    std::vector<std::pair<double, TetId>> q;
    for (TetId t : tets)
        if (mesh.tet_alive(t) && bad(mesh, t)) q.emplace_back(tet_quality(mesh, t, quality), t);
    std::sort(q.begin(), q.end());
    q.erase(std::unique(q.begin(), q.end()), q.end());
    std::vector<TetId> out(q.size());
    for (size_t i = 0; i < q.size(); ++i) out[i] = q[i].second;
    return out;
}

bool QualityBound::all_good(const TetMesh& mesh, const std::vector<TetId>& tets) const {
    for (TetId t : tets)
        if (mesh.tet_alive(t) && bad(mesh, t)) return false;
    return true;
}

}  // namespace remesh

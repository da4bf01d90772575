#include "support/surface_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace remesh::test {

std::vector<Tri> surface_triangles(const TetMesh& mesh) {
    std::vector<Tri> out;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (mesh.is_boundary_face(t, f)) {
                    const auto v = mesh.face_vertices(t, f);
                    out.push_back({mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])});
                }
    return out;
}

double point_triangle_distance(const Vec3& p, const Tri& t) {
    const Vec3 &a = t[0], &b = t[1], &c = t[2];
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return (p - a).norm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return (p - b).norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + (d1 / (d1 - d3)) * ab)).norm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return (p - c).norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + (d2 / (d2 - d6)) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b))).norm();
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0)) {  // degenerate: its edges
        double d = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
            const Vec3 &u = t[k], &w = t[(k + 1) % 3];
            const Vec3 e = w - u;
            const double len2 = e.squaredNorm();
            const double s = len2 > 0 ? std::clamp((p - u).dot(e) / len2, 0.0, 1.0) : 0.0;
            d = std::min(d, (p - (u + s * e)).norm());
        }
        return d;
    }
    const double v = vb / denom, w = vc / denom;
    return (p - (a + v * ab + w * ac)).norm();
}

double sampled_one_sided(const std::vector<Tri>& from, const std::vector<Tri>& to, int level) {
    double worst = 0;
    for (const Tri& t : from)
        for (int i = 0; i <= level; ++i)
            for (int j = 0; i + j <= level; ++j) {
                const Vec3 p = (i * t[0] + j * t[1] + (level - i - j) * t[2]) / static_cast<double>(level);
                double d = std::numeric_limits<double>::infinity();
                for (const Tri& u : to) d = std::min(d, point_triangle_distance(p, u));
                worst = std::max(worst, d);
            }
    return worst;
}

}  // namespace remesh::test

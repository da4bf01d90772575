#include "dynamic/safe_fraction.hpp"

#include "core/parallel_util.hpp"

#include <remesh/parallel.hpp>

#include <algorithm>
#include <cmath>

namespace remesh {

namespace {

double det(const Vec3& x, const Vec3& y, const Vec3& z) { return x.dot(y.cross(z)); }

}  // namespace

VolumeCubic VolumeCubic::of(const std::array<Vec3, 4>& p, const std::array<Vec3, 4>& d) {
    // det(a_k + t b_k), k = 1..3, expanded by multilinearity.
    const Vec3 a1 = p[1] - p[0], a2 = p[2] - p[0], a3 = p[3] - p[0];
    const Vec3 b1 = d[1] - d[0], b2 = d[2] - d[0], b3 = d[3] - d[0];
    VolumeCubic v;
    v.c[0] = det(a1, a2, a3);
    v.c[1] = det(b1, a2, a3) + det(a1, b2, a3) + det(a1, a2, b3);
    v.c[2] = det(a1, b2, b3) + det(b1, a2, b3) + det(b1, b2, a3);
    v.c[3] = det(b1, b2, b3);
    return v;
}

double first_crossing(const VolumeCubic& v, double level) {
    const double f0 = v.c[0] - level;
    if (!(f0 > 0.0)) return 0.0;
    // |f(t) - f(0)| <= |c1| + |c2| + |c3| on [0, 1]: most tets end here.
    if (std::abs(v.c[1]) + std::abs(v.c[2]) + std::abs(v.c[3]) < f0) return 2.0;
    auto f = [&](double t) { return v(t) - level; };
    // Split (0, 1] at the cubic's critical points; on each piece f is monotone,
    // so the first piece whose right end is <= 0 holds the first crossing.
    double breaks[3];
    int nb = 0;
    const double A = 3.0 * v.c[3], B = 2.0 * v.c[2], C = v.c[1];
    if (A != 0.0) {
        const double disc = B * B - 4.0 * A * C;
        if (disc >= 0.0) {
            // Stable quadratic roots (no cancellation between -B and sqrt).
            const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
            const double r1 = q != 0.0 ? q / A : 0.0, r2 = q != 0.0 ? C / q : 0.0;
            for (double r : {r1, r2})
                if (r > 0.0 && r < 1.0) breaks[nb++] = r;
        }
    } else if (B != 0.0) {
        const double r = -C / B;
        if (r > 0.0 && r < 1.0) breaks[nb++] = r;
    }
    std::sort(breaks, breaks + nb);
    breaks[nb++] = 1.0;
    double lo = 0.0;
    for (int i = 0; i < nb; ++i) {
        double hi = breaks[i];
        if (f(hi) <= 0.0) {
            // f(lo) > 0 >= f(hi), f monotone between: bisect.
            for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
                const double mid = 0.5 * (lo + hi);
                (f(mid) > 0.0 ? lo : hi) = mid;
            }
            return lo;
        }
        lo = hi;
    }
    return 2.0;
}

Collapse first_collapse(const TetMesh& mesh, const std::vector<Vec3>& displacement, double keep, int threads) {
    const long capacity = mesh.tet_capacity();
    std::vector<Collapse> partial(static_cast<size_t>(par::chunk_count(capacity)));
    par::for_chunks(capacity, resolve_threads(threads), [&](long begin, long end, long chunk) {
        Collapse best;
        for (long i = begin; i < end; ++i) {
            const auto t = static_cast<TetId>(i);
            if (!mesh.tet_alive(t)) continue;
            const TetVertices& tv = mesh.tet(t);
            std::array<Vec3, 4> p, d;
            for (int k = 0; k < 4; ++k) p[k] = mesh.point(tv[k]), d[k] = displacement[tv[k]];
            const VolumeCubic v = VolumeCubic::of(p, d);
            if (!(v.c[0] > 0.0)) continue;
            const double f = first_crossing(v, keep * v.c[0]);
            if (f < best.fraction) best = {f, t};
        }
        partial[static_cast<size_t>(chunk)] = best;
    });
    // Chunks in handle order and a strict comparison: the first handle wins ties.
    Collapse best;
    for (const Collapse& c : partial)
        if (c.fraction < best.fraction) best = c;
    return best;
}

}  // namespace remesh

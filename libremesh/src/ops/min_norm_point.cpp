// Wolfe's nearest-point algorithm in R^3 (see min_norm_point.hpp), the search
// direction of nonsmooth smoothing (§3.2.1).
#include "ops/min_norm_point.hpp"

#include <algorithm>
#include <cmath>

namespace remesh {
namespace {

/// Minimum-norm point of the affine hull of the m <= 4 corral points:
/// y = Σ v_i p_i with Σ v_i = 1. Solves the normal equations of
/// min |p0 + Σ_k μ_k (p_k − p0)|² by a small Cholesky factorisation.
/// Returns false if the corral is (numerically) affinely dependent.
bool affine_min_norm(const Vec3* const* p, int m, Vec3& y, double v[4]) {
    if (m == 1) {
        y = *p[0];
        v[0] = 1.0;
        return true;
    }
    const int k = m - 1;
    Vec3 e[3];
    for (int i = 0; i < k; ++i) e[i] = *p[i + 1] - *p[0];
    double g[3][3], r[3];
    double diag_max = 0.0;
    for (int i = 0; i < k; ++i) {
        for (int j = 0; j <= i; ++j) g[i][j] = e[i].dot(e[j]);
        r[i] = -e[i].dot(*p[0]);
        diag_max = std::max(diag_max, g[i][i]);
    }
    if (!(diag_max > 0.0)) return false;
    // Cholesky G = L L^T in place (lower triangle).
    for (int i = 0; i < k; ++i) {
        for (int j = 0; j <= i; ++j) {
            double s = g[i][j];
            for (int l = 0; l < j; ++l) s -= g[i][l] * g[j][l];
            if (i == j) {
                if (!(s > 1e-13 * diag_max)) return false;  // affinely dependent corral
                g[i][i] = std::sqrt(s);
            } else {
                g[i][j] = s / g[j][j];
            }
        }
    }
    double mu[3];
    for (int i = 0; i < k; ++i) {  // forward: L z = r
        double s = r[i];
        for (int l = 0; l < i; ++l) s -= g[i][l] * mu[l];
        mu[i] = s / g[i][i];
    }
    for (int i = k - 1; i >= 0; --i) {  // backward: L^T mu = z
        double s = mu[i];
        for (int l = i + 1; l < k; ++l) s -= g[l][i] * mu[l];
        mu[i] = s / g[i][i];
    }
    double sum = 0.0;
    y = *p[0];
    for (int i = 0; i < k; ++i) {
        v[i + 1] = mu[i];
        sum += mu[i];
        y += mu[i] * e[i];
    }
    v[0] = 1.0 - sum;
    return true;
}

}  // namespace

Vec3 min_norm_point(const Vec3* points, int n, double* weights, MinNormInfo* info, double zero_tolerance) {
    MinNormInfo local;
    MinNormInfo& inf = info ? *info : local;
    inf = MinNormInfo{};
    if (weights)
        for (int i = 0; i < n; ++i) weights[i] = 0.0;
    if (n <= 0) {
        inf.contains_origin = true;
        return Vec3::Zero();
    }

    // Start at the input point of least norm.
    double scale2 = 0.0;
    int first = 0;
    double best = INFINITY;
    for (int i = 0; i < n; ++i) {
        const double s = points[i].squaredNorm();
        scale2 = std::max(scale2, s);
        if (s < best) {
            best = s;
            first = i;
        }
    }
    const double zero2 = zero_tolerance * zero_tolerance * scale2;
    const double eps = 1e-12 * scale2;  // optimality slack of the major cycle

    int idx[4] = {first, -1, -1, -1};
    double w[4] = {1.0, 0.0, 0.0, 0.0};
    int m = 1;
    Vec3 x = points[first];

    const Vec3* corral[4];
    double v[4];
    Vec3 y;
    const int max_cycles = 8 * n + 32;
    bool zero = false;
    while (inf.iterations < max_cycles) {
        ++inf.iterations;
        const double xx = x.squaredNorm();
        if (xx <= zero2) {
            zero = true;
            break;
        }
        if (m == 4) break;  // four affinely independent points span R^3: cannot happen unless x = 0
        // Major cycle: the point most opposed to x.
        int j = -1;
        double jmin = INFINITY;
        for (int i = 0; i < n; ++i) {
            const double s = x.dot(points[i]);
            if (s < jmin) {
                jmin = s;
                j = i;
            }
        }
        if (jmin >= xx - eps) break;  // x is optimal
        if (std::find(idx, idx + m, j) != idx + m) break;  // rounding stall
        idx[m] = j;
        w[m] = 0.0;
        ++m;
        const int added = j;

        // Minor cycles.
        bool stop = false;
        while (inf.iterations < max_cycles) {
            ++inf.iterations;
            for (int i = 0; i < m; ++i) corral[i] = &points[idx[i]];
            if (!affine_min_norm(corral, m, y, v)) {
                // Numerically dependent: drop the newest point and stop at the current x.
                const int pos = static_cast<int>(std::find(idx, idx + m, added) - idx);
                if (pos < m) {
                    for (int i = pos; i + 1 < m; ++i) {
                        idx[i] = idx[i + 1];
                        w[i] = w[i + 1];
                    }
                    --m;
                }
                stop = true;
                break;
            }
            bool interior = true;
            for (int i = 0; i < m; ++i)
                if (!(v[i] > 0.0)) interior = false;
            if (interior) {
                for (int i = 0; i < m; ++i) w[i] = v[i];
                x = y;
                break;
            }
            // Move from x towards y until the first weight reaches zero.
            double theta = 1.0;
            int drop = -1;
            for (int i = 0; i < m; ++i) {
                if (v[i] > 0.0) continue;
                const double den = w[i] - v[i];
                const double t = den > 0.0 ? w[i] / den : 0.0;
                if (t < theta || drop < 0) {
                    theta = std::min(theta, t);
                    drop = i;
                }
            }
            for (int i = 0; i < m; ++i) w[i] = (1.0 - theta) * w[i] + theta * v[i];
            w[drop] = 0.0;
            if (theta == 0.0 && idx[drop] == added) {  // the new point cannot enter: rounding stall
                stop = true;
            }
            // Remove every point whose weight vanished.
            int k = 0;
            double sum = 0.0;
            for (int i = 0; i < m; ++i)
                if (w[i] > 0.0) {
                    idx[k] = idx[i];
                    w[k] = w[i];
                    sum += w[i];
                    ++k;
                }
            if (k == 0) {  // cannot happen in exact arithmetic; restart from the best point
                idx[0] = first;
                w[0] = 1.0;
                k = 1;
                sum = 1.0;
                stop = true;
            }
            m = k;
            x = Vec3::Zero();
            for (int i = 0; i < m; ++i) {
                w[i] /= sum;
                x += w[i] * points[idx[i]];
            }
            if (stop) break;
        }
        if (stop) {
            zero = x.squaredNorm() <= zero2;
            break;
        }
    }

    if (weights)
        for (int i = 0; i < m; ++i) weights[idx[i]] = w[i];
    if (zero || x.squaredNorm() <= zero2) {
        inf.contains_origin = true;
        inf.support = 0;
        return Vec3::Zero();
    }
    inf.support = m;
    return x;
}

}  // namespace remesh

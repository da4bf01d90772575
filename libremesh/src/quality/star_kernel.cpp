// The sine measures of a whole star, kStarLanes tets at a time (see
// star_kernel.hpp). The code below is quality.cpp's compute_geometry,
// sine_values and sine_gradients written for a register of tets: the same
// operations in the same order on each lane (Eigen's 3-vector dot products
// and norms add (x + y) + z; no contraction into fused multiply-adds, see
// CMakeLists.txt), so each lane's result equals the scalar one bit for bit.
// tests/core/test_star_kernel.cpp checks that on random and degenerate tets.
#include "quality/star_kernel.hpp"

#include <algorithm>
#include <cmath>

namespace remesh {

#if !defined(__GNUC__) || defined(__clang__) || !defined(__x86_64__)
// Scalar builds (see kSimdKernels): nothing calls the kernels.
void StarFaces::assign(const std::vector<OppositeFace>& faces) { m_size = static_cast<int>(faces.size()); }
bool star_kernel_applies(const QualityOptions&) { return false; }
void star_sine_functions(const QualityOptions&, const StarFaces&, const Vec3&, double*, Vec3*) {}
int star_sine_trial(const QualityOptions&, const StarFaces&, const Vec3&, double, double& quality, double*, Vec3*) {
    quality = INFINITY;
    return -1;
}
double tet_min_sine(const Vec3&, const Vec3&, const Vec3&, const Vec3&, bool, double) { return NAN; }
#else
#pragma GCC diagnostic ignored "-Wpsabi"  // 256-bit vectors inside always-inline helpers only

namespace {

// One AVX2 and one default clone, chosen at load time. The clones have
// internal linkage behind plain functions: GCC exports the ifunc symbol of an
// external target_clones function whatever the visibility, and these are
// internals of the library.
#define REMESH_CLONES static __attribute__((target_clones("avx2", "default")))

typedef double vd __attribute__((vector_size(8 * kStarLanes)));

#define REMESH_LANES inline __attribute__((always_inline))

REMESH_LANES vd load(const double* p) {
    vd x;
    __builtin_memcpy(&x, p, sizeof x);
    return x;
}
REMESH_LANES vd splat(double s) { return vd{} + s; }
REMESH_LANES vd lanes(double x, double y, double z, double w) { return vd{x, y, z, w}; }
// Two SSE2 square roots (baseline x86-64, so in every clone): written out
// because a loop of std::sqrt vectorizes only without errno, and the flag
// does not survive link-time optimization. IEEE sqrt: the scalar's result.
typedef double v2 __attribute__((vector_size(16)));
REMESH_LANES vd vsqrt(vd x) {
    static_assert(kStarLanes == 4, "two halves of two lanes");
    const v2 lo = __builtin_ia32_sqrtpd(v2{x[0], x[1]}), hi = __builtin_ia32_sqrtpd(v2{x[2], x[3]});
    return vd{lo[0], lo[1], hi[0], hi[1]};
}

/// Lane i of the result is lane idx[i] of x (compiles to a permutation).
struct Lanes {
    int i[kStarLanes];
};
REMESH_LANES vd permute(vd x, const Lanes& idx) { return vd{x[idx.i[0]], x[idx.i[1]], x[idx.i[2]], x[idx.i[3]]}; }

struct V3 {
    vd x, y, z;
};
REMESH_LANES V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
REMESH_LANES V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
REMESH_LANES vd dot(const V3& a, const V3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

enum Field {
    kAx, kAy, kAz, kBx, kBy, kBz, kCx, kCy, kCz,
    kE01x, kE01y, kE01z, kE02x, kE02y, kE02z, kE12x, kE12y, kE12z,
    kN3x, kN3y, kN3z, kArea3, kLen01, kLen02, kLen12,
    kFields
};

/// quality.cpp's Geometry for kStarLanes tets.
struct Geometry {
    V3 e01, e02, e12, e03, e13, e23;
    V3 n[4];
    vd area[4], len[6], volume;
};

REMESH_LANES V3 load3(const StarFaces& s, int f, int t) {
    return {load(s.field(f, t)), load(s.field(f + 1, t)), load(s.field(f + 2, t))};
}

REMESH_LANES void geometry(const StarFaces& s, int t, const Vec3& d, Geometry& g) {
    const V3 a = load3(s, kAx, t), b = load3(s, kBx, t), c = load3(s, kCx, t);
    const V3 dd{splat(d.x()), splat(d.y()), splat(d.z())};
    g.e01 = load3(s, kE01x, t);
    g.e02 = load3(s, kE02x, t);
    g.e12 = load3(s, kE12x, t);
    g.n[3] = load3(s, kN3x, t);
    g.area[3] = load(s.field(kArea3, t));
    g.len[0] = load(s.field(kLen01, t));
    g.len[1] = load(s.field(kLen02, t));
    g.len[3] = load(s.field(kLen12, t));
    g.e03 = dd - a;
    g.e13 = dd - b;
    g.e23 = dd - c;
    g.n[0] = cross(g.e12, g.e13);
    g.n[1] = cross(g.e03, g.e02);
    g.n[2] = cross(g.e01, g.e03);
    for (int k = 0; k < 3; ++k) g.area[k] = 0.5 * vsqrt(dot(g.n[k], g.n[k]));
    g.len[2] = vsqrt(dot(g.e03, g.e03));
    g.len[4] = vsqrt(dot(g.e13, g.e13));
    g.len[5] = vsqrt(dot(g.e23, g.e23));
    g.volume = -dot(g.n[3], g.e03) / 6.0;
}

/// sine_values: the six (biased) sines; `biased_edge` receives the lanes the
/// bias was applied to. Returns their minimum, in min_value's order.
REMESH_LANES vd sines(const Geometry& g, bool biased, double bias, vd value[6], vd biased_edge[6]) {
    const vd zero{};
    vd q = splat(INFINITY);
    for (int e = 0; e < 6; ++e) {
        const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
        const vd aa = g.area[k] * g.area[l];
        vd s = 1.5 * g.volume * g.len[e] / aa;
        s = aa > 0.0 ? s : zero;
        if (biased) {
            const auto obtuse = dot(g.n[k], g.n[l]) > 1e-12 * (4.0 * g.area[k] * g.area[l]);
            s = obtuse ? s * bias : s;
            biased_edge[e] = obtuse ? splat(1.0) : zero;
        }
        value[e] = s;
        q = s < q ? s : q;
    }
    return q;
}

/// grad_triangle_area(w, e, area) before the division by the area.
REMESH_LANES V3 triangle_area_gradient(const V3& w, const V3& e, const vd& area) {
    const vd ee = dot(e, e), we = dot(w, e), den = 4.0 * area;
    const vd zero{};
    const auto pos = area > 0.0;
    return {pos ? (ee * w.x - we * e.x) / den : zero, pos ? (ee * w.y - we * e.y) / den : zero,
            pos ? (ee * w.z - we * e.z) / den : zero};
}

/// sine_gradients.
REMESH_LANES void sine_gradients(const Geometry& g, bool biased, double bias, const vd biased_edge[6], V3 grad[6]) {
    const vd zero{};
    const double sixth = -1.0 / 6.0;
    const V3 gv{g.n[3].x * sixth, g.n[3].y * sixth, g.n[3].z * sixth};
    V3 ga[4];
    ga[0] = triangle_area_gradient(g.e13, g.e12, g.area[0]);
    ga[1] = triangle_area_gradient(g.e03, g.e02, g.area[1]);
    ga[2] = triangle_area_gradient(g.e03, g.e01, g.area[2]);
    for (int k = 0; k < 3; ++k) ga[k] = {ga[k].x / g.area[k], ga[k].y / g.area[k], ga[k].z / g.area[k]};
    ga[3] = {zero, zero, zero};
    // grad_length: (d − p)/ℓ for the edges at d (2, 4, 5), zero otherwise.
    V3 gl[6];
    for (int e : {0, 1, 3}) gl[e] = {zero, zero, zero};
    auto unit = [&](const V3& w, const vd& len) {
        const auto pos = len > 0.0;
        return V3{pos ? w.x / len : zero, pos ? w.y / len : zero, pos ? w.z / len : zero};
    };
    gl[2] = unit(g.e03, g.len[2]);
    gl[4] = unit(g.e13, g.len[4]);
    gl[5] = unit(g.e23, g.len[5]);
    const vd v = g.volume;
    for (int e = 0; e < 6; ++e) {
        const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
        const vd ak = g.area[k], al = g.area[l], ell = g.len[e];
        const auto valid = (ak > 0.0) & (al > 0.0);
        const vd c = 1.5 / (ak * al), vl = v * ell;
        V3 r{c * ((gv.x * ell + v * gl[e].x) - vl * (ga[k].x + ga[l].x)),
             c * ((gv.y * ell + v * gl[e].y) - vl * (ga[k].y + ga[l].y)),
             c * ((gv.z * ell + v * gl[e].z) - vl * (ga[k].z + ga[l].z))};
        r = {valid ? r.x : zero, valid ? r.y : zero, valid ? r.z : zero};
        if (biased) {
            const auto b = biased_edge[e] != 0.0;
            r = {b ? r.x * bias : r.x, b ? r.y * bias : r.y, b ? r.z * bias : r.z};
        }
        grad[e] = r;
    }
}

REMESH_LANES void store(int t, int lanes, const vd value[6], const V3 grad[6], double* values, Vec3* gradients) {
    for (int i = 0; i < lanes; ++i)
        for (int e = 0; e < 6; ++e) {
            values[6 * (t + i) + e] = value[e][i];
            gradients[6 * (t + i) + e] = Vec3(grad[e].x[i], grad[e].y[i], grad[e].z[i]);
        }
}

}  // namespace

void StarFaces::assign(const std::vector<OppositeFace>& faces) {
    m_size = static_cast<int>(faces.size());
    m_padded = (m_size + kStarLanes - 1) / kStarLanes * kStarLanes;
    m_data.resize(static_cast<std::size_t>(kFields) * m_padded);
    for (int t = 0; t < m_padded; ++t) {
        const OppositeFace& f = faces[static_cast<std::size_t>(std::min(t, m_size - 1))];
        const double v[kFields] = {f.a.x(),   f.a.y(),   f.a.z(),   f.b.x(),   f.b.y(),   f.b.z(),   f.c.x(),
                                   f.c.y(),   f.c.z(),   f.e01.x(), f.e01.y(), f.e01.z(), f.e02.x(), f.e02.y(),
                                   f.e02.z(), f.e12.x(), f.e12.y(), f.e12.z(), f.n3.x(),  f.n3.y(),  f.n3.z(),
                                   f.area3,   f.len01,   f.len02,   f.len12};
        for (int k = 0; k < kFields; ++k) m_data[static_cast<std::size_t>(k) * m_padded + t] = v[k];
    }
}

// One tet, its faces and edges across the lanes: compute_geometry's four
// normals n_k = P_k × Q_k with P = (e12, e03, e01, e02), Q = (e13, e02, e03,
// e01), their norms, the six lengths and the six sines, each lane with the
// scalar code's operations.
REMESH_CLONES
double tet_min_sine_clones(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, bool biased, double bias) {
    const V3 p = V3{lanes(c.x(), d.x(), b.x(), c.x()), lanes(c.y(), d.y(), b.y(), c.y()), lanes(c.z(), d.z(), b.z(), c.z())} -
                 V3{lanes(b.x(), a.x(), a.x(), a.x()), lanes(b.y(), a.y(), a.y(), a.y()), lanes(b.z(), a.z(), a.z(), a.z())};
    const V3 q = V3{lanes(d.x(), c.x(), d.x(), b.x()), lanes(d.y(), c.y(), d.y(), b.y()), lanes(d.z(), c.z(), d.z(), b.z())} -
                 V3{lanes(b.x(), a.x(), a.x(), a.x()), lanes(b.y(), a.y(), a.y(), a.y()), lanes(b.z(), a.z(), a.z(), a.z())};
    const V3 n = cross(p, q);
    const vd area = 0.5 * vsqrt(dot(n, n));
    const vd lp = vsqrt(dot(p, p));  // |e12|, |e03|, |e01|, |e02|
    const Vec3 e23 = d - c;
    const V3 r{lanes(q.x[0], e23.x(), q.x[0], e23.x()), lanes(q.y[0], e23.y(), q.y[0], e23.y()),
               lanes(q.z[0], e23.z(), q.z[0], e23.z())};
    const vd lr = vsqrt(dot(r, r));  // |e13|, |e23|, ...
    const double volume = -((n.x[3] * p.x[1] + n.y[3] * p.y[1]) + n.z[3] * p.z[1]) / 6.0;  // -n3·e03 / 6
    // Edges 0-3 (kEdgeVertex: 01, 02, 03, 12) and 4-5 (13, 23), faces per kEdgeFaces.
    constexpr Lanes kLengthOrder{2, 3, 1, 0};
    const vd len[2] = {permute(lp, kLengthOrder), lr};
    constexpr Lanes face_k[2] = {{2, 1, 1, 0}, {0, 0, 0, 0}}, face_l[2] = {{3, 3, 2, 3}, {2, 1, 2, 1}};
    double worst = INFINITY;
    for (int h = 0; h < 2; ++h) {
        const vd ak = permute(area, face_k[h]), al = permute(area, face_l[h]);
        const vd aa = ak * al;
        vd sine = 1.5 * volume * len[h] / aa;
        sine = aa > 0.0 ? sine : vd{};
        if (biased) {
            const V3 nk{permute(n.x, face_k[h]), permute(n.y, face_k[h]), permute(n.z, face_k[h])};
            const V3 nl{permute(n.x, face_l[h]), permute(n.y, face_l[h]), permute(n.z, face_l[h])};
            sine = dot(nk, nl) > 1e-12 * (4.0 * ak * al) ? sine * bias : sine;
        }
        for (int e = 0; e < (h == 0 ? 4 : 2); ++e) worst = sine[e] < worst ? sine[e] : worst;  // min_sine_value's order
    }
    return worst;
}

bool star_kernel_applies(const QualityOptions& opt) {
    return !opt.tensor && sine_measure(opt.measure);
}

REMESH_CLONES
void star_sine_functions_clones(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double* values,
                         Vec3* gradients) {
    const bool biased = opt.measure == Measure::biased_min_sine;
    for (int t = 0; t < star.size(); t += kStarLanes) {
        Geometry g;
        geometry(star, t, d, g);
        vd value[6], biased_edge[6];
        sines(g, biased, opt.obtuse_bias, value, biased_edge);
        V3 grad[6];
        sine_gradients(g, biased, opt.obtuse_bias, biased_edge, grad);
        store(t, std::min(kStarLanes, star.size() - t), value, grad, values, gradients);
    }
}

REMESH_CLONES
int star_sine_trial_clones(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double floor, double& quality,
                    double* values, Vec3* gradients) {
    const bool biased = opt.measure == Measure::biased_min_sine;
    double worst = INFINITY;
    for (int t = 0; t < star.size(); t += kStarLanes) {
        Geometry g;
        geometry(star, t, d, g);
        vd value[6], biased_edge[6];
        const vd q = sines(g, biased, opt.obtuse_bias, value, biased_edge);
        const int lanes = std::min(kStarLanes, star.size() - t);
        for (int i = 0; i < lanes; ++i)
            if (q[i] <= floor) {
                quality = q[i];
                return t + i;
            }
        for (int i = 0; i < lanes; ++i) worst = std::min(worst, q[i]);
        V3 grad[6];
        sine_gradients(g, biased, opt.obtuse_bias, biased_edge, grad);
        store(t, lanes, value, grad, values, gradients);
    }
    quality = worst;
    return -1;
}

double tet_min_sine(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, bool biased, double bias) {
    return tet_min_sine_clones(a, b, c, d, biased, bias);
}

void star_sine_functions(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double* values,
                         Vec3* gradients) {
    star_sine_functions_clones(opt, star, d, values, gradients);
}

int star_sine_trial(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double floor, double& quality,
                    double* values, Vec3* gradients) {
    return star_sine_trial_clones(opt, star, d, floor, quality, values, gradients);
}

#endif

}  // namespace remesh

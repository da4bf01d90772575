// Tetrahedron quality measures and their gradients with respect to the fourth
// vertex d (reference chapter 2: Table 2.1 for the measures, Table 2.2 for the
// quantities V, A_k, ℓ, ℓrms, Z and their gradients).
//
// Sign convention: the library orients tets so that (b-a)x(c-a).(d-a) > 0,
// which is the mirror image of the convention of Table 2.2 (there
// V = det[t u v]/6 with t=a-d, u=b-d, v=c-d, which is minus ours). All
// formulas below are written for our convention; the gradients are those of
// Table 2.2 with the sign of V (and of ∇V) flipped.
#include <remesh/quality.hpp>

#include "quality/dihedral_range.hpp"
#include "quality/opposite_face.hpp"
#include "quality/star_kernel.hpp"

#include <remesh/error.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

namespace remesh {
namespace {

constexpr double kSqrt2 = 1.4142135623730950488;
constexpr double kSqrt3 = 1.7320508075688772935;
constexpr double kPi = 3.14159265358979323846;
constexpr double kObtuseTolerance = 1e-12;

/// Quantities of Figure 2.3 / Table 2.2 shared by all measures.
struct Geometry {
    Vec3 e01, e02, e03, e12, e13, e23;  // edge vectors e_ij = p_j - p_i
    Vec3 n[4];                          // outward face normals, |n_k| = 2 A_k (kFaceVertex order)
    double area[4];                     // A_k, face opposite vertex k
    double len[6];                      // ℓ_e, kEdgeVertex order
    double volume;                      // signed volume V
};

/// The part of the geometry that does not depend on d (face abc).
inline void compute_face_geometry(const Vec3& a, const Vec3& b, const Vec3& c, Geometry& g) {
    g.e01 = b - a;
    g.e02 = c - a;
    g.e12 = c - b;
    g.n[3] = g.e02.cross(g.e01);
    g.area[3] = 0.5 * g.n[3].norm();
    g.len[0] = g.e01.norm();
    g.len[1] = g.e02.norm();
    g.len[3] = g.e12.norm();
}

/// The rest, given the face part in g.
inline void complete_geometry(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Geometry& g) {
    g.e03 = d - a;
    g.e13 = d - b;
    g.e23 = d - c;
    // Outward normals following kFaceVertex: face 0 = (1,2,3), 1 = (0,3,2),
    // 2 = (0,1,3), 3 = (0,2,1).
    g.n[0] = g.e12.cross(g.e13);
    g.n[1] = g.e03.cross(g.e02);
    g.n[2] = g.e01.cross(g.e03);
    for (int k = 0; k < 3; ++k) g.area[k] = 0.5 * g.n[k].norm();
    g.len[2] = g.e03.norm();
    g.len[4] = g.e13.norm();
    g.len[5] = g.e23.norm();
    // V = (b-a)x(c-a).(d-a)/6 = -n3.(d-a)/6.
    g.volume = -g.n[3].dot(g.e03) / 6.0;
}

// Written out rather than compute_face_geometry + complete_geometry: GCC 12
// schedules the fused form better (whole-mesh tet_qualities ran ~30 % slower
// through the two-part form; docs/performance.md "Parallelism"). Same values.
inline void compute_geometry(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, Geometry& g) {
    g.e01 = b - a;
    g.e02 = c - a;
    g.e03 = d - a;
    g.e12 = c - b;
    g.e13 = d - b;
    g.e23 = d - c;
    g.n[0] = g.e12.cross(g.e13);
    g.n[1] = g.e03.cross(g.e02);
    g.n[2] = g.e01.cross(g.e03);
    g.n[3] = g.e02.cross(g.e01);
    for (int k = 0; k < 4; ++k) g.area[k] = 0.5 * g.n[k].norm();
    g.len[0] = g.e01.norm();
    g.len[1] = g.e02.norm();
    g.len[2] = g.e03.norm();
    g.len[3] = g.e12.norm();
    g.len[4] = g.e13.norm();
    g.len[5] = g.e23.norm();
    g.volume = -g.n[3].dot(g.e03) / 6.0;
}

/// Geometry of (f.a, f.b, f.c, d) from a prepared face: the same values as compute_geometry.
inline void compute_geometry(const OppositeFace& f, const Vec3& d, Geometry& g) {
    g.e01 = f.e01;
    g.e02 = f.e02;
    g.e12 = f.e12;
    g.n[3] = f.n3;
    g.area[3] = f.area3;
    g.len[0] = f.len01;
    g.len[1] = f.len02;
    g.len[3] = f.len12;
    complete_geometry(f.a, f.b, f.c, d, g);
}

/// Signed sine of the dihedral angle at edge e (Table 2.1): 3V/2 · ℓ_e/(A_k A_l).
inline double edge_sine(const Geometry& g, int e) {
    const double aa = g.area[kEdgeFaces[e][0]] * g.area[kEdgeFaces[e][1]];
    if (!(aa > 0.0)) return 0.0;
    return 1.5 * g.volume * g.len[e] / aa;
}

/// True if the dihedral angle at edge e is obtuse: the outward normals of the
/// two faces make an acute angle (cos θ = -n_k.n_l / |n_k||n_l| < 0). A
/// relative tolerance of 1e-12 on cos θ keeps right angles computed with
/// rounding error (e.g. in a Kuhn mesh with coordinates i/3) acute.
inline bool edge_obtuse(const Geometry& g, int e) {
    const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
    return g.n[k].dot(g.n[l]) > kObtuseTolerance * (4.0 * g.area[k] * g.area[l]);
}

inline double edge_angle(const Geometry& g, int e) {
    const Vec3& nk = g.n[kEdgeFaces[e][0]];
    const Vec3& nl = g.n[kEdgeFaces[e][1]];
    const double s = nk.cross(nl).norm();
    const double c = -nk.dot(nl);
    if (s == 0.0 && c == 0.0) return 0.0;  // a zero-area face
    return std::atan2(s, c);
}

inline double edge_cos(const Geometry& g, int e) {
    const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
    const double aa = 4.0 * g.area[k] * g.area[l];
    if (!(aa > 0.0)) return 1.0;  // a zero-area face: angle 0 as in edge_angle
    return std::clamp(-g.n[k].dot(g.n[l]) / aa, -1.0, 1.0);
}

inline double lrms2(const Geometry& g) {
    double s = 0.0;
    for (double l : g.len) s += l * l;
    return s / 6.0;
}

/// 6√2 V / ℓrms³ (§2.1.3).
inline double volume_length_value(const Geometry& g) {
    const double l2 = lrms2(g);
    if (!(l2 > 0.0)) return 0.0;
    return 6.0 * kSqrt2 * g.volume / (l2 * std::sqrt(l2));
}

/// W with Z = |W| (Table 2.2), in terms of t = a-d = -e03, u = b-d = -e13,
/// v = c-d = -e23: W = |t|² u×v + |u|² v×t + |v|² t×u. R_circ = Z / (12|V|).
inline Vec3 circum_w(const Geometry& g) {
    return (g.len[2] * g.len[2]) * g.e13.cross(g.e23) + (g.len[4] * g.len[4]) * g.e23.cross(g.e03) +
           (g.len[5] * g.len[5]) * g.e03.cross(g.e13);
}

inline double area_sum(const Geometry& g) { return g.area[0] + g.area[1] + g.area[2] + g.area[3]; }

/// 3 r_in / R_circ = 108 V|V| / (Z ΣA) (r_in = 3|V|/ΣA, R = Z/(12|V|)), signed.
inline double radius_ratio_value(const Geometry& g, double z) {
    const double zs = z * area_sum(g);
    if (!(zs > 0.0)) return 0.0;
    return 108.0 * g.volume * std::abs(g.volume) / zs;
}

/// 6√3 V / sqrt(Z ΣA) (Table 2.1) = sign(V) sqrt(|radius ratio|).
inline double sqrt_radius_ratio_value(const Geometry& g, double z) {
    const double zs = z * area_sum(g);
    if (!(zs > 0.0)) return 0.0;
    return 6.0 * kSqrt3 * g.volume / std::sqrt(zs);
}

// ---- gradients with respect to d (Table 2.2) ------------------------------

/// ∇V = (b-a)x(c-a)/6 = -n3/6.
inline Vec3 grad_volume(const Geometry& g) { return g.n[3] * (-1.0 / 6.0); }

/// Gradient of the area of triangle (p, q, d) with respect to d, where
/// w = d - p and e = q - p: (|e|² w - (w.e) e) / (4A) (Table 2.2, A_a..A_c).
inline Vec3 grad_triangle_area(const Vec3& w, const Vec3& e, double area) {
    if (!(area > 0.0)) return Vec3::Zero();
    return (e.squaredNorm() * w - w.dot(e) * e) / (4.0 * area);
}

/// ∇A_k for k = 0..3 (A_3 does not depend on d).
inline void grad_areas(const Geometry& g, Vec3 ga[4]) {
    ga[0] = grad_triangle_area(g.e13, g.e12, g.area[0]);  // face b c d
    ga[1] = grad_triangle_area(g.e03, g.e02, g.area[1]);  // face a c d
    ga[2] = grad_triangle_area(g.e03, g.e01, g.area[2]);  // face a b d
    ga[3] = Vec3::Zero();
}

/// ∇ℓ_e: (d - p)/ℓ for the three edges ending at d, zero for the others.
inline Vec3 grad_length(const Geometry& g, int e) {
    switch (e) {
        case 2: return g.len[2] > 0.0 ? Vec3(g.e03 / g.len[2]) : Vec3::Zero();
        case 4: return g.len[4] > 0.0 ? Vec3(g.e13 / g.len[4]) : Vec3::Zero();
        case 5: return g.len[5] > 0.0 ? Vec3(g.e23 / g.len[5]) : Vec3::Zero();
        default: return Vec3::Zero();
    }
}

/// Gradient of the signed sine at edge e (Table 2.1):
/// 3/2 [A_k A_l (∇V ℓ + V ∇ℓ) - V ℓ (∇A_k A_l + A_k ∇A_l)] / (A_k A_l)².
/// ga_rel[k] = ∇A_k / A_k (each face is shared by three edges: divided once).
inline Vec3 grad_edge_sine(const Geometry& g, int e, const Vec3& gv, const Vec3 ga_rel[4]) {
    const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
    const double ak = g.area[k], al = g.area[l];
    if (!(ak > 0.0 && al > 0.0)) return Vec3::Zero();
    const double ell = g.len[e], v = g.volume;
    return (1.5 / (ak * al)) * (gv * ell + v * grad_length(g, e) - (v * ell) * (ga_rel[k] + ga_rel[l]));
}

inline Vec3 grad_volume_length(const Geometry& g, const Vec3& gv) {
    const double l2 = lrms2(g);
    if (!(l2 > 0.0)) return Vec3::Zero();
    // ∇ℓrms² = (1/3)((d-a)+(d-b)+(d-c)); q = 6√2 V (ℓrms²)^(-3/2).
    const Vec3 gl2 = (g.e03 + g.e13 + g.e23) / 3.0;
    const double l3 = l2 * std::sqrt(l2);
    return 6.0 * kSqrt2 * (gv / l3 - (1.5 * g.volume / (l3 * l2)) * gl2);
}

/// ∇Z = (1/Z) Σ_cyc [ -2 ((u×v).W) t + |t|² (u-v)×W ] over (t,u,v) cyclic.
/// With t=-e03, u=-e13, v=-e23.
inline Vec3 grad_z(const Geometry& g, const Vec3& w, double z) {
    if (!(z > 0.0)) return Vec3::Zero();
    const Vec3 t = -g.e03, u = -g.e13, v = -g.e23;
    const double tt = g.len[2] * g.len[2], uu = g.len[4] * g.len[4], vv = g.len[5] * g.len[5];
    const Vec3 r = -2.0 * (u.cross(v).dot(w) * t + v.cross(t).dot(w) * u + t.cross(u).dot(w) * v) +
                   (tt * (u - v) + uu * (v - t) + vv * (t - u)).cross(w);
    return r / z;
}

inline Vec3 grad_radius_ratio(const Geometry& g, const Vec3& gv, const Vec3 ga[4], const Vec3& w, double z,
                              bool square_root) {
    const double s = area_sum(g);
    const double zs = z * s;
    if (!(zs > 0.0)) return Vec3::Zero();
    const Vec3 gzs = grad_z(g, w, z) * s + z * (ga[0] + ga[1] + ga[2]);
    const double v = g.volume;
    if (square_root) {
        // q = 6√3 V (ZS)^(-1/2)
        const double r = 1.0 / std::sqrt(zs);
        return 6.0 * kSqrt3 * (gv * r - (0.5 * v * r / zs) * gzs);
    }
    // q = 108 V|V| / (ZS)
    return 108.0 * ((2.0 * std::abs(v) / zs) * gv - (v * std::abs(v) / (zs * zs)) * gzs);
}

inline double min_sine_value(const Geometry& g, bool biased, double bias) {
    double q = std::numeric_limits<double>::infinity();
    for (int e = 0; e < 6; ++e) {
        double s = edge_sine(g, e);
        if (biased && edge_obtuse(g, e)) s *= bias;
        q = std::min(q, s);
    }
    return q;
}

}  // namespace

const char* measure_name(Measure m) {
    switch (m) {
        case Measure::min_sine: return "minsine";
        case Measure::biased_min_sine: return "biasedminsine";
        case Measure::volume_length: return "vlrms3";
        case Measure::radius_ratio: return "radiusratio";
        case Measure::sqrt_radius_ratio: return "sqrtradiusratio";
    }
    return "unknown";
}

Measure parse_measure(const std::string& name) {
    std::string lower(name);
    std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char ch) { return std::tolower(ch); });
    for (Measure m : {Measure::min_sine, Measure::biased_min_sine, Measure::volume_length, Measure::radius_ratio,
                      Measure::sqrt_radius_ratio})
        if (lower == measure_name(m)) return m;
    throw OptionError("unknown quality measure '" + name +
                      "' (valid: minsine, biasedminsine, vlrms3, radiusratio, sqrtradiusratio)");
}

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return (b - a).cross(c - a).dot(d - a) / 6.0;
}

std::array<double, 6> dihedral_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    Geometry g;
    compute_geometry(a, b, c, d, g);
    std::array<double, 6> out;
    for (int e = 0; e < 6; ++e) out[e] = edge_angle(g, e);
    return out;
}

std::array<double, 6> dihedral_angles(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c,
                                      const Vec3& d) {
    if (!opt.tensor) return dihedral_angles(a, b, c, d);
    const auto p = isotropic_image(opt.tensor, a, b, c, d);  // §7.2: angles in isotropic space
    return dihedral_angles(p[0], p[1], p[2], p[3]);
}

namespace {

// The cosine test of DihedralRange::contains: 1 inside, 0 outside, -1 when
// only atan2 can tell. cos θ = -n_k.n_l / (|n_k||n_l|) from the normals
// atan2 uses (4 A_k A_l = |n_k||n_l| up to rounding), so the two differ by a
// few ulps; a margin of 1e-9 (about 1e-9
// rad of angle at 30°) leaves every tet it decides on the same side.
int dihedral_cosines_within(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double cos_lo, double cos_hi) {
    constexpr double kMargin = 1e-9;
    // The outward normals of compute_geometry (kFaceVertex order), and only
    // them: edge lengths and volume are not needed here.
    const Vec3 e01 = b - a, e02 = c - a, e03 = d - a, e12 = c - b, e13 = d - b;
    const Vec3 n[4] = {e12.cross(e13), e03.cross(e02), e01.cross(e03), e02.cross(e01)};
    const double len[4] = {n[0].norm(), n[1].norm(), n[2].norm(), n[3].norm()};
    bool undecided = false;
    for (int e = 0; e < 6; ++e) {
        const int k = kEdgeFaces[e][0], l = kEdgeFaces[e][1];
        const double aa = len[k] * len[l];
        if (!(aa > 0.0)) return -1;  // a degenerate face: atan2's conventions decide
        const double cosine = -n[k].dot(n[l]) / aa;
        if (cosine > cos_lo + kMargin || cosine < cos_hi - kMargin) return 0;  // below lo or above hi
        if (!(cosine <= cos_lo - kMargin && cosine >= cos_hi + kMargin)) undecided = true;
    }
    return undecided ? -1 : 1;
}

}  // namespace

DihedralRange::DihedralRange(double lo, double hi) : m_lo(lo), m_hi(hi), m_cos_lo(std::cos(lo)), m_cos_hi(std::cos(hi)) {}

bool DihedralRange::contains(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c,
                             const Vec3& d) const {
    std::array<Vec3, 4> p{a, b, c, d};
    if (opt.tensor) p = isotropic_image(opt.tensor, a, b, c, d);  // §7.2: angles in isotropic space
    const int quick = dihedral_cosines_within(p[0], p[1], p[2], p[3], m_cos_lo, m_cos_hi);
    if (quick >= 0) return quick == 1;
    const std::array<double, 6> angles = dihedral_angles(p[0], p[1], p[2], p[3]);
    const auto [mn, mx] = std::minmax_element(angles.begin(), angles.end());
    return !(*mn < m_lo) && !(*mx > m_hi);
}

namespace {

/// The isotropic measure (no tensor) of the tet with geometry g.
double iso_quality(const QualityOptions& opt, const Geometry& g) {
    switch (opt.measure) {
        case Measure::min_sine: return min_sine_value(g, false, 1.0);
        case Measure::biased_min_sine: return min_sine_value(g, true, opt.obtuse_bias);
        case Measure::volume_length: return volume_length_value(g);
        case Measure::radius_ratio: return radius_ratio_value(g, circum_w(g).norm());
        case Measure::sqrt_radius_ratio: return sqrt_radius_ratio_value(g, circum_w(g).norm());
    }
    return 0.0;
}

/// The values of the isotropic quality functions (no gradients).
int iso_values(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
               double values[6]) {
    Geometry g;
    compute_geometry(a, b, c, d, g);
    switch (opt.measure) {
        case Measure::min_sine:
        case Measure::biased_min_sine: {
            const bool biased = opt.measure == Measure::biased_min_sine;
            for (int e = 0; e < 6; ++e) {
                values[e] = edge_sine(g, e);
                if (biased && edge_obtuse(g, e)) values[e] *= opt.obtuse_bias;
            }
            return 6;
        }
        case Measure::volume_length: values[0] = volume_length_value(g); return 1;
        case Measure::radius_ratio: values[0] = radius_ratio_value(g, circum_w(g).norm()); return 1;
        case Measure::sqrt_radius_ratio: values[0] = sqrt_radius_ratio_value(g, circum_w(g).norm()); return 1;
    }
    return 0;
}

/// The six signed (biased, §2.1.2) sines; biased_edge[e] tells whether the
/// bias was applied to edge e.
inline void sine_values(const QualityOptions& opt, const Geometry& g, double values[6], bool biased_edge[6]) {
    const bool biased = opt.measure == Measure::biased_min_sine;
    for (int e = 0; e < 6; ++e) {
        values[e] = edge_sine(g, e);
        biased_edge[e] = biased && edge_obtuse(g, e);
        if (biased_edge[e]) values[e] *= opt.obtuse_bias;
    }
}

/// Their gradients with respect to d.
inline void sine_gradients(const QualityOptions& opt, const Geometry& g, const bool biased_edge[6],
                           Vec3 gradients[6]) {
    const Vec3 gv = grad_volume(g);
    Vec3 ga[4];
    grad_areas(g, ga);
    // Unused where the area is 0 (grad_edge_sine); ∇A_3 = 0, and 0 / A_3 = 0.
    for (int k = 0; k < 3; ++k) ga[k] /= g.area[k];
    for (int e = 0; e < 6; ++e) {
        gradients[e] = grad_edge_sine(g, e, gv, ga);
        if (biased_edge[e]) gradients[e] *= opt.obtuse_bias;
    }
}

/// The quality of a tet from its function values: their minimum, taken in
/// the order of tet_quality (min_sine_value) so that it is the same number.
inline double min_value(const double* values, int n) {
    double q = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) q = std::min(q, values[i]);
    return q;
}

/// The isotropic quality functions and their gradients (no tensor) of the
/// tet with geometry g.
int iso_functions(const QualityOptions& opt, const Geometry& g, double values[6], Vec3 gradients[6]) {
    const Vec3 gv = grad_volume(g);
    switch (opt.measure) {
        case Measure::min_sine:
        case Measure::biased_min_sine: {
            bool biased_edge[6];
            sine_values(opt, g, values, biased_edge);
            sine_gradients(opt, g, biased_edge, gradients);
            return 6;
        }
        case Measure::volume_length:
            values[0] = volume_length_value(g);
            gradients[0] = grad_volume_length(g, gv);
            return 1;
        case Measure::radius_ratio:
        case Measure::sqrt_radius_ratio: {
            Vec3 ga[4];
            grad_areas(g, ga);
            const Vec3 w = circum_w(g);
            const double z = w.norm();
            const bool root = opt.measure == Measure::sqrt_radius_ratio;
            values[0] = root ? sqrt_radius_ratio_value(g, z) : radius_ratio_value(g, z);
            gradients[0] = grad_radius_ratio(g, gv, ga, w, z, root);
            return 1;
        }
    }
    return 0;
}

double iso_quality(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    // The sine measures: the same number, computed in SIMD lanes.
    if (kSimdKernels && sine_measure(opt.measure))
        return tet_min_sine(a, b, c, d, opt.measure == Measure::biased_min_sine, opt.obtuse_bias);
    Geometry g;
    compute_geometry(a, b, c, d, g);
    return iso_quality(opt, g);
}

int iso_functions(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                  double values[6], Vec3 gradients[6]) {
    Geometry g;
    compute_geometry(a, b, c, d, g);
    return iso_functions(opt, g, values, gradients);
}

inline Mat3 tensor_at_barycenter(const TensorField& f, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return f.is_constant() ? f(a) : f(0.25 * (a + b + c + d));
}

/// Relative step of the central differences of E(x) in anisotropic gradients.
constexpr double kTensorStep = 1e-4;

}  // namespace

std::array<Vec3, 4> isotropic_image(const TensorField& tensor, const Vec3& a, const Vec3& b, const Vec3& c,
                                    const Vec3& d) {
    if (!tensor) return {Vec3::Zero(), Vec3(b - a), Vec3(c - a), Vec3(d - a)};
    const Mat3 E = tensor_at_barycenter(tensor, a, b, c, d);  // §7.1: one E for the whole tet
    return {Vec3::Zero(), Vec3(E * (b - a)), Vec3(E * (c - a)), Vec3(E * (d - a))};
}

double tet_quality(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    if (!opt.tensor) return iso_quality(opt, a, b, c, d);
    // §7.1: the quality of the image (E a, E b, E c, E d) in isotropic space.
    const auto p = isotropic_image(opt.tensor, a, b, c, d);
    return iso_quality(opt, p[0], p[1], p[2], p[3]);
}

int quality_functions(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                      double values[6], Vec3 gradients[6]) {
    if (!opt.tensor) return iso_functions(opt, a, b, c, d, values, gradients);
    // Chain rule through the map d' = E(m)(d − a), m = (a+b+c+d)/4 (§7.1):
    //   ∂f/∂d = Eᵀ ∇_{d'} f + (1/4) ∂f/∂m |_{vertices fixed}.
    // E is symmetric, so Eᵀ = E. The second term (E varies with the
    // barycenter) is a central difference of f over E(m ± h e_k).
    const Mat3 E = tensor_at_barycenter(opt.tensor, a, b, c, d);
    const Vec3 pb = b - a, pc = c - a, pd = d - a;
    const int n = iso_functions(opt, Vec3::Zero(), E * pb, E * pc, E * pd, values, gradients);
    for (int i = 0; i < n; ++i) gradients[i] = E.transpose() * gradients[i];
    if (opt.tensor.is_constant()) return n;
    const double longest = std::max({pb.norm(), pc.norm(), pd.norm(), (c - b).norm(), (d - b).norm(), (d - c).norm()});
    const double h = kTensorStep * longest;
    if (!(h > 0)) return n;
    const Vec3 m = 0.25 * (a + b + c + d);
    double plus[6], minus[6];
    for (int k = 0; k < 3; ++k) {
        Vec3 dm = Vec3::Zero();
        dm[k] = h;
        const Mat3 Ep = opt.tensor(m + dm), Em = opt.tensor(m - dm);
        iso_values(opt, Vec3::Zero(), Ep * pb, Ep * pc, Ep * pd, plus);
        iso_values(opt, Vec3::Zero(), Em * pb, Em * pc, Em * pd, minus);
        for (int i = 0; i < n; ++i) gradients[i][k] += 0.25 * (plus[i] - minus[i]) / (2.0 * h);
    }
    return n;
}

Vec3 tet_quality_gradient(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    double values[6];
    Vec3 gradients[6];
    const int n = quality_functions(opt, a, b, c, d, values, gradients);
    int best = 0;
    for (int i = 1; i < n; ++i)
        if (values[i] < values[best]) best = i;
    return gradients[best];
}

void prepare_opposite_face(const Vec3& a, const Vec3& b, const Vec3& c, OppositeFace& f) {
    Geometry g;
    compute_face_geometry(a, b, c, g);
    f.a = a;
    f.b = b;
    f.c = c;
    f.e01 = g.e01;
    f.e02 = g.e02;
    f.e12 = g.e12;
    f.n3 = g.n[3];
    f.area3 = g.area[3];
    f.len01 = g.len[0];
    f.len02 = g.len[1];
    f.len12 = g.len[3];
}

double tet_quality(const QualityOptions& opt, const OppositeFace& f, const Vec3& d) {
    if (opt.tensor) return tet_quality(opt, f.a, f.b, f.c, d);  // E depends on d through the barycenter
    if (kSimdKernels && sine_measure(opt.measure))
        return tet_min_sine(f.a, f.b, f.c, d, opt.measure == Measure::biased_min_sine, opt.obtuse_bias);
    Geometry g;
    compute_geometry(f, d, g);
    return iso_quality(opt, g);
}

int quality_functions(const QualityOptions& opt, const OppositeFace& f, const Vec3& d, double values[6],
                      Vec3 gradients[6]) {
    if (opt.tensor) return quality_functions(opt, f.a, f.b, f.c, d, values, gradients);
    Geometry g;
    compute_geometry(f, d, g);
    return iso_functions(opt, g, values, gradients);
}

int quality_functions_if_above(const QualityOptions& opt, const OppositeFace& f, const Vec3& d, double floor,
                               double& quality, double values[6], Vec3 gradients[6]) {
    const bool sines = sine_measure(opt.measure);
    if (opt.tensor || !sines) {  // the gradients cost little more than the values here
        const int n = quality_functions(opt, f, d, values, gradients);
        quality = n == 1 ? values[0] : min_value(values, n);  // the smooth measures: the value itself
        return n;
    }
    Geometry g;
    compute_geometry(f, d, g);
    bool biased_edge[6];
    sine_values(opt, g, values, biased_edge);
    quality = min_value(values, 6);
    if (quality > floor) sine_gradients(opt, g, biased_edge, gradients);
    return 6;
}

double TetMeasures::get(Measure m) const {
    switch (m) {
        case Measure::min_sine: return min_sine;
        case Measure::biased_min_sine: return biased_min_sine;
        case Measure::volume_length: return volume_length;
        case Measure::radius_ratio: return radius_ratio;
        case Measure::sqrt_radius_ratio: return sqrt_radius_ratio;
    }
    return 0.0;
}

TetMeasures tet_measures(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double obtuse_bias,
                         bool with_angles) {
    Geometry g;
    compute_geometry(a, b, c, d, g);
    TetMeasures m;
    m.volume = g.volume;
    double ms = std::numeric_limits<double>::infinity(), bs = ms;
    for (int e = 0; e < 6; ++e) {
        const double s = edge_sine(g, e);
        ms = std::min(ms, s);
        bs = std::min(bs, edge_obtuse(g, e) ? s * obtuse_bias : s);
        m.dihedral_cos[e] = edge_cos(g, e);
        if (with_angles) m.dihedral[e] = edge_angle(g, e);
    }
    m.min_sine = ms;
    m.biased_min_sine = bs;
    m.volume_length = volume_length_value(g);
    const double z = circum_w(g).norm();
    m.radius_ratio = radius_ratio_value(g, z);
    m.sqrt_radius_ratio = sqrt_radius_ratio_value(g, z);
    return m;
}

TetMeasures tet_measures(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                         bool with_angles) {
    if (!opt.tensor) return tet_measures(a, b, c, d, opt.obtuse_bias, with_angles);
    const auto p = isotropic_image(opt.tensor, a, b, c, d);
    TetMeasures m = tet_measures(p[0], p[1], p[2], p[3], opt.obtuse_bias, with_angles);
    m.volume = signed_volume(a, b, c, d);  // physical
    return m;
}

std::array<double, 7> thresholded_mean_thresholds(Measure m) {
    // Table 4.1 (§4.3).
    if (m == Measure::min_sine || m == Measure::biased_min_sine) {
        const double deg[7] = {1, 5, 10, 15, 25, 35, 45};
        std::array<double, 7> t;
        for (int i = 0; i < 7; ++i) t[i] = std::sin(deg[i] * kPi / 180.0);
        return t;
    }
    return {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
}

}  // namespace remesh

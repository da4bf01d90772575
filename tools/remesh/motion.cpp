#include "motion.hpp"

#include <remesh/error.hpp>

#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

namespace remesh::cli {

MotionKind parse_motion(const std::string& s) {
    if (s == "twist") return MotionKind::twist;
    if (s == "pinch") return MotionKind::pinch;
    if (s == "stretch") return MotionKind::stretch;
    if (s == "bow") return MotionKind::bow;
    throw OptionError("--motion must be twist, pinch, stretch or bow, got '" + s + "'");
}

Motion::Motion(const MotionParameters& p, const std::vector<Vec3>& pts) : m_p(p) {
    if (pts.empty()) throw OptionError("deform: the mesh has no vertices");
    m_lo = m_hi = pts.front();
    for (const Vec3& x : pts) m_lo = m_lo.cwiseMin(x), m_hi = m_hi.cwiseMax(x);
    m_center = 0.5 * (m_lo + m_hi);
    const Vec3 ext = m_hi - m_lo;
    int longest = 0;
    for (int k = 1; k < 3; ++k)
        if (ext[k] > ext[longest]) longest = k;
    m_axis = p.axis >= 0 ? p.axis : longest;
    // Bowing deflects along the longest of the other two sides.
    const int a = (m_axis + 1) % 3, b = (m_axis + 2) % 3;
    m_side = ext[a] >= ext[b] ? a : b;
    if (!(ext[m_axis] > 0)) throw OptionError("deform: the mesh is flat along the motion axis");
    if (!(p.fixed_fraction >= 0 && p.fixed_fraction < 1)) throw OptionError("--fixed-fraction must be in [0, 1)");
    if (!(p.pinch_depth >= 0 && p.pinch_depth < 1)) throw OptionError("--pinch-depth must be in [0, 1)");
    if (!(p.stretch_factor >= 1)) throw OptionError("--stretch-factor must be >= 1");
    if (!std::isfinite(p.twist_degrees) || !std::isfinite(p.bow_amplitude)) throw OptionError("motion parameters must be finite");
    // Finite but huge parameters (--angle 1e308, --stretch-factor 1e308)
    // overflow mid-motion, and the mesher would reject the positions only
    // after output was written: refused here, before anything is read.
    if (!finite_on_box())
        throw OptionError("motion parameters too large: the motion moves the mesh to non-finite positions");
}

// The extremes of every motion are at phase 0.5 (stretch) or 1 and, along
// the axis, at the ends or the middle (bow): the 27 points of the bounding
// box at halves cover them.
bool Motion::finite_on_box() const {
    for (int i = 0; i < 27; ++i) {
        const Vec3 t(0.5 * (i % 3), 0.5 * (i / 3 % 3), 0.5 * (i / 9));
        const Vec3 x = m_lo + (m_hi - m_lo).cwiseProduct(t);
        for (const double s : {0.5, 1.0}) {
            const Vec3 y = position(x, s);
            if (!y.allFinite() || !rest_position(y, s).allFinite()) return false;
        }
    }
    return true;
}

bool Motion::fixed(const Vec3& x) const {
    if (m_p.kind != MotionKind::twist || m_p.fixed_fraction <= 0) return false;
    const double len = m_hi[m_axis] - m_lo[m_axis];
    return x[m_axis] <= m_lo[m_axis] + m_p.fixed_fraction * len;
}

double Motion::axis_phase(double x_axis) const {
    return (x_axis - m_lo[m_axis]) / (m_hi[m_axis] - m_lo[m_axis]);  // 0..1 along the axis
}

double Motion::twist_angle(double u, double s) const {
    // Rotation grows linearly from the end of the fixed region to the free end (Fig. 9.2).
    const double f = m_p.fixed_fraction;
    const double w = std::clamp((u - f) / (1.0 - f), 0.0, 1.0);
    return s * w * m_p.twist_degrees * M_PI / 180.0;
}

double Motion::pinch_scale(double u, double s) const {
    // The cross-section shrinks around the axis, most in the middle.
    const double g = std::exp(-std::pow((u - 0.5) / 0.2, 2));
    return 1.0 - s * m_p.pinch_depth * g;
}

double Motion::stretch_log_factor(double s) const {
    // ×f over the first half, then down to ×1/f (geometric in time).
    const double lf = std::log(m_p.stretch_factor);
    return s <= 0.5 ? 2.0 * s * lf : lf - 2.0 * (s - 0.5) * 2.0 * lf;
}

Vec3 Motion::position(const Vec3& x, double s) const { return map(x, s, +1.0); }

Vec3 Motion::rest_position(const Vec3& y, double s) const { return map(y, s, -1.0); }

// Twist, pinch and bow keep the axis coordinate, stretch scales it about the
// low end: each motion is inverted by running it with the opposite sign
// (rotation, deflection, log-factor) or the reciprocal scale.
Vec3 Motion::map(const Vec3& x, double s, double direction) const {
    const double len = m_hi[m_axis] - m_lo[m_axis];
    const double u = axis_phase(x[m_axis]);
    Vec3 axis_dir = Vec3::Zero();
    axis_dir[m_axis] = 1.0;
    Vec3 c = m_center;
    c[m_axis] = x[m_axis];
    switch (m_p.kind) {
        case MotionKind::twist: {
            const Eigen::AngleAxisd R(direction * twist_angle(u, s), axis_dir);
            return c + R * (x - c);
        }
        case MotionKind::pinch: {
            const double scale = pinch_scale(u, s);
            return c + (direction > 0 ? scale : 1.0 / scale) * (x - c);
        }
        case MotionKind::stretch: {
            Vec3 y = x;
            y[m_axis] = m_lo[m_axis] + std::exp(direction * stretch_log_factor(s)) * (x[m_axis] - m_lo[m_axis]);
            return y;
        }
        case MotionKind::bow: {
            Vec3 y = x;
            y[m_side] += direction * s * m_p.bow_amplitude * len * std::sin(M_PI * u);
            return y;
        }
    }
    return x;
}

}  // namespace remesh::cli

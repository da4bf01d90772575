#pragma once
// Scripted deformations for `remesh deform` (reference §9.1-9.3): a position
// for every material point (rest position) at a phase of the motion.
#include <remesh/types.hpp>

#include <string>
#include <vector>

namespace remesh::cli {

enum class MotionKind { twist, pinch, stretch, bow };

struct MotionParameters {
    MotionKind kind = MotionKind::twist;
    int axis = -1;                 ///< 0/1/2, or -1 = the longest side of the bounding box
    double twist_degrees = 360.0;  ///< twist: total rotation of the free end
    double fixed_fraction = 0.25;  ///< twist: the part of the length at the low end held fixed
    double pinch_depth = 0.5;      ///< pinch: radius reduction at the middle (fraction)
    double stretch_factor = 5.0;   ///< stretch: ×f then ×1/f
    double bow_amplitude = 0.25;   ///< bow: sideways deflection at the middle / length
};

/// A motion fitted to a mesh's bounding box.
class Motion {
public:
    Motion(const MotionParameters& p, const std::vector<Vec3>& rest_points);
    /// Position of the material point at rest position x, at phase s in
    /// [0, 1] (0 = rest, 1 = extreme). The stretch motion runs its two
    /// halves (stretch, then compress) over s in [0, 0.5] and [0.5, 1].
    Vec3 position(const Vec3& x, double s) const;
    /// The inverse: the rest position of the material point found at y at
    /// phase s (every motion keeps the axis coordinate's order and is
    /// invertible in closed form).
    Vec3 rest_position(const Vec3& y, double s) const;
    /// True if the material point at x never moves (twist's fixed region).
    bool fixed(const Vec3& x) const;
    int axis() const { return m_axis; }

private:
    Vec3 map(const Vec3& x, double s, double direction) const;
    bool finite_on_box() const;
    double axis_phase(double x_axis) const;
    double twist_angle(double u, double s) const;
    double pinch_scale(double u, double s) const;
    double stretch_log_factor(double s) const;

    MotionParameters m_p;
    int m_axis = 0, m_side = 1;
    Vec3 m_lo, m_hi, m_center;
};

MotionKind parse_motion(const std::string& s);

}  // namespace remesh::cli

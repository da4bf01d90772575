#pragma once
// Whether a tet's dihedral angles lie in a range, decided without atan2 for
// nearly every tet: the angle-goal scans (goal_region.cpp) ask it of the whole
// mesh once or more per pass, and six atan2 per tet were their main cost.
#include <remesh/quality.hpp>

namespace remesh {

/// A range [lo, hi] of dihedral angles (radians) and its cosines.
class DihedralRange {
public:
    DihedralRange(double lo, double hi);
    /// True iff every entry of dihedral_angles(opt, a, b, c, d) lies in the
    /// range: the same answer, bit for bit. The cosines of the angles decide
    /// each tet whose angles are all clearly inside the range, or one clearly
    /// outside it; only a tet with an angle within rounding of lo or hi, or
    /// with a degenerate face, has its angles computed with atan2.
    bool contains(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) const;

private:
    double m_lo, m_hi, m_cos_lo, m_cos_hi;
};

}  // namespace remesh

#pragma once
// How far a straight-line move of the vertices can go before a tet inverts.
// Along x(t) = p + t·d every tet's signed volume is a cubic in t; the first
// root in (0, 1] over all tets bounds the safe fraction of the move (used by
// the step's safe sub-steps, dynamic.hpp).
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

/// Signed volume (×6) of a tet whose corners move as p_k + t·d_k, as the
/// coefficients of c0 + c1 t + c2 t² + c3 t³.
struct VolumeCubic {
    double c[4] = {0, 0, 0, 0};
    double operator()(double t) const { return ((c[3] * t + c[2]) * t + c[1]) * t + c[0]; }
    static VolumeCubic of(const std::array<Vec3, 4>& p, const std::array<Vec3, 4>& d);
};

/// First t in (0, 1] where the cubic reaches `level` (coming from above), or a
/// value > 1 if it stays above it on (0, 1]. Requires v(0) > level.
double first_crossing(const VolumeCubic& v, double level);

/// The first collapse of a tet along a straight-line move: the fraction and
/// the tet (the smallest handle among equal fractions).
struct Collapse {
    double fraction = 2.0;  ///< > 1 if no tet collapses on (0, 1]
    TetId tet = kNone;      ///< kNone if no tet collapses on (0, 1]
};

/// Over the alive tets of `mesh` (positively oriented at the current
/// positions), with vertex handle v moving by displacement[v]: the smallest
/// first crossing of the level where a tet keeps `keep` × its current signed
/// volume (keep = 0: the first inversion), and that tet; fraction 2.0 if no
/// tet reaches it on (0, 1]. Tets already non-positive are skipped (nothing
/// to protect). Parallel over tets; the result does not depend on the thread
/// count.
Collapse first_collapse(const TetMesh& mesh, const std::vector<Vec3>& displacement, double keep, int threads);

}  // namespace remesh

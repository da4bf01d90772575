#pragma once
// Is a triangle within a distance ε of a union of triangles? The test behind
// the hausdorff boundary mode's acceptance of a surface change
// (ops/surface_bound.hpp, docs/hausdorff.md).
//
// It proves coverage, never estimates it:
//  - the distance to one triangle P is a convex function, so if the three
//    corners of a (sub-)triangle τ are within ε of the same P, every point of
//    τ is (the maximum of a convex function over τ is at a corner);
//  - otherwise τ is split at its edge midpoints into four and each part is
//    tested, down to `max_depth` levels;
//  - at the deepest level, the distance is 1-Lipschitz: every point of τ is
//    within R (the largest distance from τ's centroid c to its corners) of c,
//    so d(x) <= d(c) + R, and τ passes if d(c) + R <= ε.
// A part of τ farther than ε from every triangle of `relevant` (when given)
// needs no test: the caller knows those points are covered by triangles it
// did not list (see surface_bound.cpp). Returns false when coverage could not
// be proven (a corner of τ farther than ε from every piece, or the deepest
// level reached), so a false may be conservative; a true never is wrong up to
// the rounding of the distances (the caller passes an ε shrunk for that).
#include "geometry/surface_distance.hpp"

#include <vector>

namespace remesh {

struct CoverOptions {
    double eps = 0.0;
    int max_depth = 5;
    /// If non-null: only the points of the triangle within eps of one of these
    /// need to be covered.
    const std::vector<Triangle3>* relevant = nullptr;
};

/// True if every point of `t` (restricted to CoverOptions::relevant) is
/// proven within opt.eps of the union of `pieces`.
bool triangle_within(const Triangle3& t, const std::vector<Triangle3>& pieces, const CoverOptions& opt);

/// Squared distance from p to triangle t (CGAL).
double squared_distance_to_triangle(const Vec3& p, const Triangle3& t);

}  // namespace remesh

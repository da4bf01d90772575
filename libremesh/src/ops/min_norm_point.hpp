#pragma once
// Point of minimum norm in the convex hull of a few 3-vectors (internal header).
//
// This is the search direction of nonsmooth optimization-based smoothing
// (reference §3.2.1, Figure 3.6): the point nearest the origin on the convex
// hull of the gradients of the active quality functions. If the hull contains
// the origin no direction improves every active function and smoothing stops.
//
// Algorithm: Wolfe's method ("Finding the nearest point in a polytope",
// Math. Programming 11, 1976), specialised to R^3: a "corral" of at most four
// affinely independent points is maintained together with the barycentric
// weights of the current point x; a major cycle adds the point minimizing
// x·p, minor cycles move x towards the minimum-norm point of the corral's
// affine hull and drop points whose weight reaches zero. Finite; in practice
// a handful of cycles for the ~1-30 points smoothing produces. No allocation.
#include <remesh/types.hpp>

namespace remesh {

/// Diagnostics of one min_norm_point call.
struct MinNormInfo {
    int support = 0;       ///< points with positive weight at the result (0 if the result is zero)
    int iterations = 0;    ///< major + minor cycles
    bool contains_origin = false;  ///< the result was snapped to exactly zero
};

/// @brief Point of minimum Euclidean norm in conv{points[0], ..., points[n-1]}.
///
/// Returns exactly Vec3::Zero() when the hull contains the origin, which is
/// decided up to a relative tolerance: the result is snapped to zero when its
/// norm is at most zero_tolerance · max_i |points[i]| (the absolute rounding
/// error of the method is of that order). Returns zero for n == 0.
/// Optimality is certified up to rounding: x·p_i >= |x|² − 1e-12·max|p|² for
/// every input point p_i.
/// @param weights if non-null, receives n convex weights (summing to 1) with
///        x = Σ weights[i]·points[i] (before snapping).
Vec3 min_norm_point(const Vec3* points, int n, double* weights = nullptr, MinNormInfo* info = nullptr,
                    double zero_tolerance = 1e-12);

}  // namespace remesh

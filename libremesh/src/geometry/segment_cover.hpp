#pragma once
// Is a segment within a distance ε of a union of segments? The feature-line
// half of the hausdorff mode's test (ops/surface_bound.hpp), the 1-D
// counterpart of triangle_cover.hpp. A proof, never an estimate:
//  - the distance to one segment P is convex along a segment σ, so if both
//    ends of σ are within ε of the same P, all of σ is;
//  - otherwise σ is halved, down to `max_depth` levels;
//  - at the last level, by 1-Lipschitz continuity, d(x) <= d(m) + h for
//    every x of σ with midpoint m and half-length h.
// With `relevant`, a part of σ proven farther than ε from every segment of it
// (d(m, relevant) − h > ε) needs no cover. False when coverage could not be
// proven, so a false may be conservative.
#include "geometry/curve_distance.hpp"

#include <vector>

namespace remesh {

struct SegmentCoverOptions {
    double eps = 0.0;
    int max_depth = 12;
    const std::vector<Segment3>* relevant = nullptr;
};

/// True if every point of `s` (restricted to SegmentCoverOptions::relevant)
/// is proven within opt.eps of the union of `pieces`.
bool segment_within(const Segment3& s, const std::vector<Segment3>& pieces, const SegmentCoverOptions& opt);

/// Squared distance from p to the segment [a, b] (CGAL; a point if a == b).
double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace remesh

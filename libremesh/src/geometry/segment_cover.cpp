// Proof of coverage of a segment by convexity and halving (segment_cover.hpp).
#include "geometry/segment_cover.hpp"

#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace remesh {

namespace {

// Distances are rounded values either way (the callers' ε carries a margin),
// so the plain double kernel serves.
using DistanceKernel = CGAL::Simple_cartesian<double>;
inline DistanceKernel::Point_3 D(const Vec3& v) { return DistanceKernel::Point_3(v.x(), v.y(), v.z()); }

double distance_to_union(const Vec3& p, const std::vector<Segment3>& pieces) {
    double d2 = std::numeric_limits<double>::infinity();
    for (const Segment3& q : pieces) d2 = std::min(d2, squared_distance_to_segment(p, q[0], q[1]));
    return std::sqrt(d2);
}

bool covered(const Vec3& a, const Vec3& b, const std::vector<Segment3>& pieces, const SegmentCoverOptions& opt,
             int depth) {
    const Vec3 m = 0.5 * (a + b);
    const double h = 0.5 * (b - a).norm();
    if (opt.relevant && distance_to_union(m, *opt.relevant) - h > opt.eps) return true;
    const double eps2 = opt.eps * opt.eps;
    for (const Segment3& q : pieces)
        if (squared_distance_to_segment(a, q[0], q[1]) <= eps2 && squared_distance_to_segment(b, q[0], q[1]) <= eps2)
            return true;
    if (depth >= opt.max_depth) return distance_to_union(m, pieces) + h <= opt.eps;
    return covered(a, m, pieces, opt, depth + 1) && covered(m, b, pieces, opt, depth + 1);
}

}  // namespace

double squared_distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    if (a == b) return (p - a).squaredNorm();
    return CGAL::squared_distance(D(p), DistanceKernel::Segment_3(D(a), D(b)));
}

bool segment_within(const Segment3& s, const std::vector<Segment3>& pieces, const SegmentCoverOptions& opt) {
    return covered(s[0], s[1], pieces, opt, 0);
}

}  // namespace remesh

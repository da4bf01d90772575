#include <catch2/catch.hpp>

#include "geometry/segment_cover.hpp"

#include <algorithm>
#include <cmath>
#include <random>

using namespace remesh;

namespace {

// Independent of the library's CGAL-based distance.
double distance_to_segment(const Vec3& p, const Segment3& s) {
    const Vec3 e = s[1] - s[0];
    const double t = e.squaredNorm() > 0 ? std::clamp((p - s[0]).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (s[0] + t * e)).norm();
}

double sampled_distance(const Segment3& s, const std::vector<Segment3>& to, int samples = 2000) {
    double worst = 0;
    for (int i = 0; i <= samples; ++i) {
        const Vec3 p = s[0] + (double(i) / samples) * (s[1] - s[0]);
        double d = INFINITY;
        for (const Segment3& q : to) d = std::min(d, distance_to_segment(p, q));
        worst = std::max(worst, d);
    }
    return worst;
}

// A jagged polyline from (0,0,0) to (1,0,0), n pieces, offsets in ±amplitude.
std::vector<Segment3> jagged_line(int n, double amplitude, std::mt19937& rng) {
    std::uniform_real_distribution<double> h(-amplitude, amplitude);
    std::vector<Vec3> p;
    for (int i = 0; i <= n; ++i) p.emplace_back(double(i) / n, i > 0 && i < n ? h(rng) : 0.0, i > 0 && i < n ? h(rng) : 0.0);
    std::vector<Segment3> out;
    for (int i = 0; i < n; ++i) out.push_back({p[i], p[i + 1]});
    return out;
}

}  // namespace

TEST_CASE("segment_within: a segment is within eps of itself, of a copy eps/2 away, not 2 eps away", "[geometry][hausdorff]") {
    const Segment3 s = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
    SegmentCoverOptions o;
    o.eps = 0.01;
    CHECK(segment_within(s, {s}, o));
    CHECK(segment_within(s, {{Vec3(0, 0.005, 0), Vec3(1, 0.005, 0)}}, o));
    CHECK_FALSE(segment_within(s, {{Vec3(0, 0.02, 0), Vec3(1, 0.02, 0)}}, o));
    CHECK_FALSE(segment_within(s, {}, o));
    // Two halves cover it, a gap of 3 eps in the middle does not.
    CHECK(segment_within(s, {{Vec3(0, 0, 0), Vec3(0.5, 0, 0)}, {Vec3(0.5, 0, 0), Vec3(1, 0, 0)}}, o));
    CHECK_FALSE(segment_within(s, {{Vec3(0, 0, 0), Vec3(0.485, 0, 0)}, {Vec3(0.515, 0, 0), Vec3(1, 0, 0)}}, o));
    // Only the part near `relevant` must be covered.
    const std::vector<Segment3> left = {{Vec3(0, 0, 0), Vec3(0.3, 0, 0)}};
    o.relevant = &left;
    CHECK(segment_within(s, {{Vec3(0, 0, 0), Vec3(0.4, 0, 0)}}, o));
    CHECK_FALSE(segment_within(s, {{Vec3(0, 0, 0), Vec3(0.2, 0, 0)}}, o));
}

TEST_CASE("segment_within never accepts a chord farther than eps from a jagged line (dense sampling)",
          "[geometry][hausdorff]") {
    std::mt19937 rng(5);
    int accepted = 0, rejected = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const std::vector<Segment3> line = jagged_line(3 + trial % 5, 0.02, rng);
        std::uniform_real_distribution<double> u(0.0, 1.0), y(-0.03, 0.03);
        const Segment3 chord = {Vec3(u(rng) * 0.5, y(rng), y(rng)), Vec3(0.5 + u(rng) * 0.5, y(rng), y(rng))};
        SegmentCoverOptions o;
        o.eps = std::uniform_real_distribution<double>(0.005, 0.06)(rng);
        const double d = sampled_distance(chord, line);
        if (segment_within(chord, line, o)) {
            ++accepted;
            CHECK(d <= o.eps);
        } else {
            ++rejected;
            // Conservative only near the bound: well inside it, the proof succeeds.
            CHECK(d > 0.9 * o.eps);
        }
    }
    CHECK(accepted > 50);
    CHECK(rejected > 50);
}

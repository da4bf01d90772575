#include <catch2/catch.hpp>

#include "geometry/triangle_cover.hpp"
#include "support/surface_sampling.hpp"

#include <random>

using namespace remesh;

namespace {

// A bumpy height-field patch over [0, 1]², n × n cells, heights in ±amplitude.
std::vector<Triangle3> bumpy_patch(int n, double amplitude, std::mt19937& rng) {
    std::uniform_real_distribution<double> h(-amplitude, amplitude);
    std::vector<std::vector<Vec3>> p(n + 1, std::vector<Vec3>(n + 1));
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) p[i][j] = Vec3(double(i) / n, double(j) / n, h(rng));
    std::vector<Triangle3> out;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            out.push_back({p[i][j], p[i + 1][j], p[i + 1][j + 1]});
            out.push_back({p[i][j], p[i + 1][j + 1], p[i][j + 1]});
        }
    return out;
}

std::vector<test::Tri> as_tris(const std::vector<Triangle3>& v) { return {v.begin(), v.end()}; }

}  // namespace

TEST_CASE("triangle_within: a triangle is within eps of itself, of a copy eps/2 away, not 2 eps away", "[geometry][hausdorff]") {
    const Triangle3 t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    CoverOptions o;
    o.eps = 0.01;
    CHECK(triangle_within(t, {t}, o));
    const Vec3 up(0, 0, 0.005), far(0, 0, 0.02);
    CHECK(triangle_within(t, {{t[0] + up, t[1] + up, t[2] + up}}, o));
    CHECK_FALSE(triangle_within(t, {{t[0] + far, t[1] + far, t[2] + far}}, o));
    CHECK_FALSE(triangle_within(t, {}, o));
}

TEST_CASE("triangle_within: a face split into three (coplanar pieces) covers it", "[geometry][hausdorff]") {
    // No single piece covers the face: only the pieces together do (the
    // projection test), with an eps far below the face's size.
    const Triangle3 t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.3, 0.9, 0.1)};
    const Vec3 c = (t[0] + t[1] + t[2]) / 3.0;
    const std::vector<Triangle3> fan = {{t[0], t[1], c}, {t[1], t[2], c}, {t[2], t[0], c}};
    CoverOptions o;
    o.eps = 1e-6;
    CHECK(triangle_within(t, fan, o));
    // Lifting the centre by 2 eps off the plane uncovers the face's middle.
    const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
    const Vec3 lifted = c + 2e-6 * n;
    CHECK_FALSE(triangle_within(t, {{t[0], t[1], lifted}, {t[1], t[2], lifted}, {t[2], t[0], lifted}}, o));
}

TEST_CASE("triangle_within: tilted pieces cover the parts where they stay within eps, without subdivision",
          "[geometry][hausdorff]") {
    // Three large planes over the face, each rising in x: each is within eps
    // of only a band of it, and the bands overlap. No piece covers a corner
    // of every part and no subdivision is allowed, so only the in-plane
    // strips can prove it; steeper planes leave gaps, and then it is false
    // (the true distance there is above eps).
    const Triangle3 t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    const double eps = 0.01;
    auto planes = [&](double slope) {
        std::vector<Triangle3> out;
        for (double x0 : {0.0, 0.5, 1.0}) {
            auto lift = [&](double x, double y) { return Vec3(x, y, slope * eps * (x - x0)); };
            out.push_back({lift(-1, -1), lift(3, -1), lift(-1, 3)});
        }
        return out;
    };
    CoverOptions o;
    o.eps = eps;
    o.max_depth = 0;
    CHECK(triangle_within(t, planes(3.0), o));
    CHECK_FALSE(triangle_within(t, planes(5.0), o));
    // Sanity of the false case: at x = 0.25 every plane is 1.25 eps above.
    for (const Triangle3& p : planes(5.0)) CHECK(std::sqrt(squared_distance_to_triangle(Vec3(0.25, 0.1, 0), p)) > eps);
}

TEST_CASE("triangle_within never claims coverage that dense sampling refutes", "[geometry][hausdorff]") {
    std::mt19937 rng(20261222);
    long proven = 0, refused = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const double eps = std::uniform_real_distribution<double>(0.002, 0.05)(rng);
        const std::vector<Triangle3> patch = bumpy_patch(4, 2 * eps, rng);
        std::uniform_real_distribution<double> xy(0.1, 0.9), z(-2.5 * eps, 2.5 * eps);
        Triangle3 t;
        for (Vec3& x : t) x = Vec3(xy(rng), xy(rng), z(rng));
        CoverOptions o;
        o.eps = eps;
        o.max_depth = trial % 4;
        // Half the trials: only the part near a few of the pieces matters.
        std::vector<Triangle3> relevant;
        if (trial % 2) {
            relevant.assign(patch.begin(), patch.begin() + 8);
            o.relevant = &relevant;
        }
        const bool ok = triangle_within(t, patch, o);
        (ok ? proven : refused) += 1;
        if (!ok) continue;
        INFO("trial " << trial << " eps " << eps);
        // Independent check on the points that had to be covered.
        const std::vector<test::Tri> pieces = as_tris(patch);
        const int level = 40;
        for (int i = 0; i <= level; ++i)
            for (int j = 0; i + j <= level; ++j) {
                const Vec3 p = (i * t[0] + j * t[1] + (level - i - j) * t[2]) / double(level);
                if (o.relevant) {
                    double near = 1e300;
                    for (const Triangle3& r : relevant) near = std::min(near, test::point_triangle_distance(p, r));
                    if (near > eps) continue;
                }
                double d = 1e300;
                for (const test::Tri& q : pieces) d = std::min(d, test::point_triangle_distance(p, q));
                REQUIRE(d <= eps * (1 + 1e-9));
            }
    }
    // Both outcomes occur: the test is not vacuous.
    CHECK(proven > 20);
    CHECK(refused > 20);
}

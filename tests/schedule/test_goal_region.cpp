// Goal-driven runs (schedule/goal_region.hpp): which tets miss an angle goal,
// and the quality from which a tet surely meets it.
#include <catch2/catch.hpp>

#include "schedule/goal_region.hpp"

#include <remesh/quality.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

using namespace remesh;

TEST_CASE("a tet whose quality reaches goal_sufficient_quality meets the angle goals", "[schedule][goal]") {
    struct Goal {
        double lo, hi;
    };
    const Goal goals[] = {{17.49, 147.30}, {30, 180}, {0, 150}, {40, 120}, {15.04, 150.62}};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (Measure measure : {Measure::biased_min_sine, Measure::min_sine}) {
        QualityOptions q;
        q.measure = measure;
        for (const Goal& g : goals) {
            const double s = goal_sufficient_quality(q, g.lo, g.hi);
            INFO(measure_name(measure) << " goal " << g.lo << "/" << g.hi << " sufficient " << s);
            REQUIRE(std::isfinite(s));
            // Tets near the regular one, some reaching s: the bound is not
            // vacuous, and every tet at or above it meets the goal.
            long reaching = 0;
            for (int k = 0; k < 20000; ++k) {
                const double j = 0.45 * u(rng);
                auto p = [&](double x, double y, double z) { return Vec3(x + j * (u(rng) - 0.5), y + j * (u(rng) - 0.5), z + j * (u(rng) - 0.5)); };
                Vec3 a = p(1, 1, 1), b = p(1, -1, -1), c = p(-1, 1, -1), d = p(-1, -1, 1);
                if (signed_volume(a, b, c, d) < 0) std::swap(a, b);
                if (!(signed_volume(a, b, c, d) > 0)) continue;
                const double quality = tet_quality(q, a, b, c, d);
                const auto angles = dihedral_angles(a, b, c, d);
                const auto [mn, mx] = std::minmax_element(angles.begin(), angles.end());
                const double lo = *mn * 180.0 / M_PI, hi = *mx * 180.0 / M_PI;
                if (quality >= s) {
                    ++reaching;
                    CHECK(lo >= g.lo - 1e-9);
                    CHECK(hi <= g.hi + 1e-9);
                }
            }
            CHECK(reaching > 100);
        }
    }
    // No finite value where the measure is not the angles' sine or the
    // maximum goal is acute.
    QualityOptions radius;
    radius.measure = Measure::radius_ratio;
    CHECK(goal_sufficient_quality(radius, 20, 150) == std::numeric_limits<double>::infinity());
    CHECK(goal_sufficient_quality(QualityOptions{}, 20, 85) == std::numeric_limits<double>::infinity());
}

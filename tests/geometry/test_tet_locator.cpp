#include <catch2/catch.hpp>

#include "geometry/tet_intersection.hpp"
#include "geometry/tet_locator.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

using namespace remesh;

namespace {

using Tet = std::array<Vec3, 4>;
using Entry = TetLocator::Entry;

/// A Kuhn-triangulated cube [0,1]^3 with n^3 cells, interior vertices jittered
/// (so faces are not axis-aligned), ids scrambled, optionally shifted far away.
std::vector<Entry> jittered_cube(int n, std::mt19937& rng, const Vec3& offset = Vec3::Zero()) {
    MeshData d = test::kuhn_cube(n);
    std::uniform_real_distribution<double> u(-0.15 / n, 0.15 / n);
    for (Vec3& p : d.points)
        if ((p.array() > 0).all() && (p.array() < 1).all()) p += Vec3(u(rng), u(rng), u(rng));
    std::vector<Entry> tets;
    for (std::size_t i = 0; i < d.tets.size(); ++i) {
        const auto& t = d.tets[i];
        Tet x = {d.points[t[0]] + offset, d.points[t[1]] + offset, d.points[t[2]] + offset, d.points[t[3]] + offset};
        REQUIRE(tet_signed_volume(x) > 0);
        tets.emplace_back(static_cast<int>((i * 7919) % 100003) + 5, x);  // distinct, unordered ids
    }
    return tets;
}

double min_weight(const Tet& t, const Vec3& p) {
    const auto w = barycentric_coordinates(t, p);
    return *std::min_element(w.begin(), w.end());
}

const Tet& tet_with_id(const std::vector<Entry>& tets, int id) {
    for (const Entry& e : tets)
        if (e.first == id) return e.second;
    FAIL("no tet with id " << id);
    return tets.front().second;
}

/// The documented choice among containing tets, by brute force: the largest
/// smallest barycentric coordinate, ties to the smaller id.
int brute_force_containing(const std::vector<Entry>& tets, const Vec3& p) {
    int best = -1;
    double best_min = -1;
    for (const Entry& e : tets) {
        const double m = min_weight(e.second, p);
        if (m >= -TetLocator::kInsideTolerance && (best < 0 || m > best_min || (m == best_min && e.first < best))) {
            best = e.first;
            best_min = m;
        }
    }
    return best;
}

double brute_force_distance(const std::vector<Entry>& tets, const Vec3& p) {
    double d = std::numeric_limits<double>::infinity();
    for (const Entry& e : tets) d = std::min(d, point_tet_distance(e.second, p));
    return d;
}

void check_weights(const TetLocator::Location& loc) {
    for (double w : loc.weights) {
        CHECK(w >= 0);
        CHECK(w <= 1);
    }
    CHECK(loc.weights[0] + loc.weights[1] + loc.weights[2] + loc.weights[3] == Approx(1.0).margin(1e-15));
}

Vec3 interpolate(const Tet& t, const std::array<double, 4>& w, const Vec3& origin = Vec3::Zero()) {
    Vec3 q = Vec3::Zero();
    for (int i = 0; i < 4; ++i) q += w[i] * (t[i] - origin);
    return q + origin;
}

}  // namespace

TEST_CASE("closest_point_in_tet is certified optimal", "[geometry][tet_locator]") {
    std::mt19937 rng(21);
    std::uniform_real_distribution<double> u(-2, 3), v(0, 1);
    for (int i = 0; i < 3000; ++i) {
        Tet t;
        for (Vec3& x : t) x = Vec3(v(rng), v(rng), v(rng));
        if (i % 10 == 0) t[3] = 0.3 * t[0] + 0.7 * t[1];  // degenerate: the hull of its faces
        if (std::abs(tet_signed_volume(t)) < 1e-3 && i % 10 != 0) continue;
        const Vec3 p(u(rng), u(rng), u(rng));
        const Vec3 q = closest_point_in_tet(t, p);
        CHECK(point_tet_distance(t, p) == Approx((p - q).norm()).margin(1e-15));
        // q is in the tet, and no vertex is nearer along any direction from q:
        // (p-q).(x-q) <= 0 for all vertices x characterizes the nearest point.
        if (i % 10 != 0) CHECK(min_weight(t, q) >= -1e-12);
        for (const Vec3& x : t) CHECK((p - q).dot(x - q) <= 1e-12);
    }
    const Tet t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    CHECK(point_tet_distance(t, Vec3(0.1, 0.1, 0.1)) == 0);
    CHECK(point_tet_distance(t, Vec3(-3, 0, 0)) == 3);
    CHECK(point_tet_distance(t, Vec3(1, 1, 1)) == Approx(2 / std::sqrt(3.0)).epsilon(1e-15));
}

TEST_CASE("candidates agree with a brute-force bounding-box scan", "[geometry][tet_locator]") {
    std::mt19937 rng(22);
    std::uniform_real_distribution<double> u(0, 10), size(0.01, 0.5), big(0, 1);
    std::vector<Entry> tets;
    for (int i = 0; i < 3000; ++i) {
        const Vec3 c(u(rng), u(rng), u(rng) * 0.2);  // a flattish cloud
        const double s = i % 100 == 0 ? 5 * big(rng) : size(rng);  // a few large tets
        Tet t;
        for (Vec3& x : t) x = c + s * Vec3(big(rng), big(rng), big(rng));
        tets.emplace_back(3 * (2999 - i), t);
    }
    const TetLocator locator(tets);
    REQUIRE(locator.size() == 3000);
    std::vector<int> got;
    for (int q = 0; q < 500; ++q) {
        Vec3 lo(u(rng) - 1, u(rng) - 1, u(rng) * 0.3 - 0.5), hi = lo + Vec3(size(rng), size(rng), size(rng)) * (q % 5 ? 1 : 8);
        if (q % 50 == 0) hi = lo;  // a point query
        if (q % 97 == 0) lo += Vec3(100, 0, 0), hi += Vec3(100, 0, 0);  // outside everything
        locator.candidates(lo, hi, got);
        std::vector<int> want;
        for (const Entry& e : tets) {
            Vec3 blo = e.second[0], bhi = e.second[0];
            for (const Vec3& x : e.second) blo = blo.cwiseMin(x), bhi = bhi.cwiseMax(x);
            if ((blo.array() <= hi.array()).all() && (lo.array() <= bhi.array()).all()) want.push_back(e.first);
        }
        std::sort(want.begin(), want.end());
        CHECK(got == want);
    }
    locator.candidates(Vec3(1, 1, 1), Vec3(0, 0, 0), got);  // inverted box
    CHECK(got.empty());
}

TEST_CASE("locate finds a containing tet with weights reproducing the point", "[geometry][tet_locator]") {
    std::mt19937 rng(23);
    for (const Vec3& offset : {Vec3(0, 0, 0), Vec3(1e6, -1e6, 2e6)}) {
        const std::vector<Entry> tets = jittered_cube(4, rng, offset);
        const TetLocator locator(tets);
        std::uniform_real_distribution<double> u(0, 1);
        for (int i = 0; i < 2000; ++i) {
            const Vec3 p = offset + Vec3(u(rng), u(rng), u(rng));
            const TetLocator::Location loc = locator.locate(p);
            REQUIRE(loc.id >= 0);
            CHECK(loc.inside);
            CHECK(loc.distance <= 1e-15);
            check_weights(loc);
            const Tet& t = tet_with_id(tets, loc.id);
            CHECK(min_weight(t, p) >= -TetLocator::kInsideTolerance);
            CHECK((interpolate(t, loc.weights, offset) - p).norm() <= 1e-12);
            CHECK(loc.id == brute_force_containing(tets, p));
        }
    }
}

TEST_CASE("points on shared vertices, edges and faces get a containing tet", "[geometry][tet_locator]") {
    std::mt19937 rng(24);
    const std::vector<Entry> tets = jittered_cube(3, rng);
    const TetLocator locator(tets);
    std::vector<Vec3> points;
    for (const Entry& e : tets) {
        const Tet& t = e.second;
        for (int i = 0; i < 4; ++i) points.push_back(t[i]);
        for (const auto& ed : kEdgeVertex) points.push_back(0.5 * (t[ed[0]] + t[ed[1]]));
        for (const auto& f : kFaceVertex) points.push_back((t[f[0]] + t[f[1]] + t[f[2]]) / 3);
    }
    for (const Vec3& p : points) {
        const TetLocator::Location loc = locator.locate(p);
        REQUIRE(loc.id >= 0);
        CHECK(loc.inside);
        check_weights(loc);
        const Tet& t = tet_with_id(tets, loc.id);
        CHECK(min_weight(t, p) >= -TetLocator::kInsideTolerance);
        CHECK((interpolate(t, loc.weights) - p).norm() <= 1e-12);
        CHECK(loc.id == brute_force_containing(tets, p));
        CHECK(locator.locate(p).id == loc.id);  // deterministic
    }
}

TEST_CASE("points outside get the nearest tet and clamped weights", "[geometry][tet_locator]") {
    std::mt19937 rng(25);
    const std::vector<Entry> tets = jittered_cube(4, rng);
    const TetLocator locator(tets);
    std::uniform_real_distribution<double> u(-1, 2), far(-50, 50);
    int outside = 0;
    for (int i = 0; i < 2000; ++i) {
        const Vec3 p = i % 10 ? Vec3(u(rng), u(rng), u(rng)) : Vec3(far(rng), far(rng), far(rng));
        if ((p.array() > -1e-9).all() && (p.array() < 1 + 1e-9).all()) continue;  // inside the cube
        ++outside;
        const TetLocator::Location loc = locator.locate(p);
        REQUIRE(loc.id >= 0);
        CHECK_FALSE(loc.inside);
        check_weights(loc);
        const double d = brute_force_distance(tets, p);
        CHECK(loc.distance == Approx(d).margin(1e-14 * (1 + d)));
        CHECK(point_tet_distance(tet_with_id(tets, loc.id), p) == loc.distance);
    }
    CHECK(outside > 1000);
}

TEST_CASE("locate searches beyond empty cells of a sparse set", "[geometry][tet_locator]") {
    // Two small clusters far apart: most grid cells are empty.
    const Tet unit = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    std::vector<Entry> tets;
    for (int i = 0; i < 20; ++i) {
        const Vec3 shift = i < 10 ? Vec3(0.1 * i, 0, 0) : Vec3(100 + 0.1 * i, 100, 100);
        tets.emplace_back(i, Tet{unit[0] + shift, unit[1] + shift, unit[2] + shift, unit[3] + shift});
    }
    const TetLocator locator(tets);
    const TetLocator::Location mid = locator.locate(Vec3(30, 30, 30));
    CHECK_FALSE(mid.inside);
    CHECK(mid.distance == Approx(brute_force_distance(tets, Vec3(30, 30, 30))).epsilon(1e-14));
    CHECK(mid.id < 10);
    const TetLocator::Location near_b = locator.locate(Vec3(70, 70, 70));
    CHECK(near_b.id >= 10);
    CHECK(near_b.distance == Approx(brute_force_distance(tets, Vec3(70, 70, 70))).epsilon(1e-14));
    // A point inside all ten overlapping tets of the first cluster.
    const TetLocator::Location in = locator.locate(Vec3(0.95, 0.01, 0.01));
    CHECK(in.inside);
    CHECK(in.id == brute_force_containing(tets, Vec3(0.95, 0.01, 0.01)));
}

TEST_CASE("locator edge cases: empty, single tet, degenerate, duplicate ids", "[geometry][tet_locator]") {
    const Tet unit = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const TetLocator none({});
    CHECK(none.empty());
    CHECK(none.locate(Vec3(0, 0, 0)).id == -1);
    std::vector<int> out = {1, 2};
    none.candidates(Vec3(0, 0, 0), Vec3(1, 1, 1), out);
    CHECK(out.empty());

    const Tet flat = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
    const TetLocator one({{42, unit}, {7, flat}});
    const TetLocator::Location loc = one.locate(Vec3(0.1, 0.1, 0));  // also in the flat tet
    CHECK(loc.id == 42);
    CHECK(loc.inside);
    const TetLocator::Location far = one.locate(Vec3(5, 5, 5));
    CHECK(far.id == 42);
    CHECK_FALSE(far.inside);
    CHECK(far.distance == Approx((Vec3(5, 5, 5) - Vec3(1, 1, 1) / 3).norm()).epsilon(1e-14));
    CHECK(far.weights[1] == Approx(1.0 / 3));  // clamped (0,1,1,1)/3 barycentrics renormalized
    one.candidates(Vec3(0.9, 0.9, -1), Vec3(2, 2, 0), out);
    CHECK(out == std::vector<int>{7, 42});  // both boxes meet it (closed boxes), ids ascending
    one.candidates(Vec3(1.5, 1.5, -1), Vec3(2, 2, 0), out);
    CHECK(out.empty());
    CHECK_THROWS_AS(TetLocator({{1, unit}, {1, flat}}), std::invalid_argument);
    CHECK_THROWS_AS(one.locate(Vec3(std::nan(""), 0, 0)), std::invalid_argument);
}

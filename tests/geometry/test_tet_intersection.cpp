#include <catch2/catch.hpp>

#include "geometry/tet_intersection.hpp"
#include "support/test_support.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace remesh;

namespace {

using Tet = std::array<Vec3, 4>;

double vol(const Tet& t) { return std::abs(tet_signed_volume(t)); }

/// A random tet with corners in [0,1]^3 and volume at least 0.01 (not a sliver).
Tet random_tet(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(0, 1);
    for (;;) {
        Tet t;
        for (Vec3& v : t) v = Vec3(u(rng), u(rng), u(rng));
        if (vol(t) > 0.01) return t;
    }
}

/// A tet with vertices i listed in reverse: the opposite orientation.
Tet flipped(const Tet& t) { return {t[3], t[2], t[1], t[0]}; }

Tet transformed(const Tet& t, double scale, const Vec3& offset) {
    Tet r;
    for (int i = 0; i < 4; ++i) r[i] = scale * t[i] + offset;
    return r;
}

/// The four tets of t coned from p to its faces (positive if p is inside).
std::vector<Tet> split_at(const Tet& t, const Vec3& p) {
    std::vector<Tet> pieces;
    for (const auto& f : kFaceVertex) pieces.push_back({t[f[0]], t[f[1]], t[f[2]], p});
    return pieces;
}

/// Overlaps of one tet with a set of tets.
std::vector<double> overlaps(const Tet& a, const std::vector<Tet>& pieces) {
    std::vector<double> v;
    for (const Tet& b : pieces) v.push_back(tet_intersection_volume(a, b));
    return v;
}

double sum(const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s;
}

std::vector<Tet> tets_of(const MeshData& d) {
    std::vector<Tet> out;
    for (const auto& t : d.tets) out.push_back({d.points[t[0]], d.points[t[1]], d.points[t[2]], d.points[t[3]]});
    return out;
}

/// The 5-tet decomposition of the unit cube: the central tet on the even
/// corners and the four corner tets cut off at the odd corners.
std::vector<Tet> five_tet_cube() {
    const Vec3 c000(0, 0, 0), c110(1, 1, 0), c101(1, 0, 1), c011(0, 1, 1);
    return {{c000, c110, c101, c011},
            {Vec3(1, 0, 0), c000, c110, c101},
            {Vec3(0, 1, 0), c000, c110, c011},
            {Vec3(0, 0, 1), c000, c101, c011},
            {Vec3(1, 1, 1), c110, c101, c011}};
}

}  // namespace

TEST_CASE("identical tets overlap in their volume, in any vertex order", "[geometry][tet_intersection]") {
    std::mt19937 rng(11);
    for (int i = 0; i < 50; ++i) {
        const Tet t = random_tet(rng);
        CHECK(tet_intersection_volume(t, t) == Approx(vol(t)).epsilon(1e-15));
        CHECK(tet_intersection_volume(t, flipped(t)) == Approx(vol(t)).epsilon(1e-15));
        CHECK(tet_intersection_volume(flipped(t), {t[1], t[2], t[0], t[3]}) == Approx(vol(t)).epsilon(1e-15));
    }
}

TEST_CASE("tet intersection is symmetric and bounded by both volumes", "[geometry][tet_intersection]") {
    std::mt19937 rng(12);
    int overlapping = 0;
    for (int i = 0; i < 2000; ++i) {
        const Tet a = random_tet(rng), b = random_tet(rng);
        const double ab = tet_intersection_volume(a, b), ba = tet_intersection_volume(b, a);
        CHECK(ab == ba);  // the roles are chosen independently of the argument order
        CHECK(ab >= 0);
        CHECK(ab <= std::min(vol(a), vol(b)));
        CHECK(tet_intersection_volume(flipped(a), b) == Approx(ab).margin(1e-15));
        overlapping += ab > 0;
    }
    CHECK(overlapping > 1000);  // the sample exercises the clipper, not only the fast paths
}

TEST_CASE("disjoint and touching tets share no volume", "[geometry][tet_intersection]") {
    const Tet t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    // Far apart; bounding boxes overlapping but separated by the plane x+y+z = 1.
    CHECK(tet_intersection_volume(t, transformed(t, 1, Vec3(5, 0, 0))) == 0);
    const Tet beyond = {Vec3(1, 1, 0), Vec3(0, 1, 1), Vec3(1, 0, 1), Vec3(0.6, 0.6, 0.6)};
    CHECK(tet_intersection_volume(t, beyond) == 0);
    CHECK(tet_intersection_volume(beyond, t) == 0);
    // Sharing a face: t and the mirror image of its apex through face 123.
    const Tet mirror = {Vec3(2.0 / 3, 2.0 / 3, 2.0 / 3), t[1], t[2], t[3]};
    CHECK(tet_intersection_volume(t, mirror) == 0);
    CHECK(tet_intersection_volume(mirror, t) == 0);
    // Sharing only an edge or a vertex.
    CHECK(tet_intersection_volume(t, {t[0], t[1], Vec3(0, -1, 0), Vec3(0.2, -0.5, -1)}) == 0);
    CHECK(tet_intersection_volume(t, {t[0], Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)}) == 0);

    // Random face-adjacent pairs (the second apex beyond the shared face).
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(0.05, 0.9);
    for (int i = 0; i < 500; ++i) {
        const Tet a = random_tet(rng);
        const Vec3 c = (a[1] + a[2] + a[3]) / 3;
        const Vec3 apex = c + u(rng) * (c - a[0]) + 0.3 * u(rng) * (a[1] - a[2]);
        const Tet b = {apex, a[1], a[2], a[3]};
        CHECK(tet_intersection_volume(a, b) <= 1e-15 * vol(a));
        CHECK(tet_intersection_volume(b, a) <= 1e-15 * vol(a));
        // Sharing an edge: the other two vertices turned half a turn about it
        // (the opposite dihedral wedge). Sharing a vertex: the point reflection
        // through it (the opposite cone). No face plane need separate these.
        const Vec3 axis = (a[1] - a[0]).normalized();
        auto turn = [&](const Vec3& p) { return 2 * (a[0] + axis * axis.dot(p - a[0])) - p; };
        const Tet edge_mate = {a[0], a[1], turn(a[2]), turn(a[3])};
        const Tet vertex_mate = {a[0], 2 * a[0] - a[1], 2 * a[0] - a[2], 2 * a[0] - a[3]};
        CHECK(tet_intersection_volume(a, edge_mate) <= 1e-15 * vol(a));
        CHECK(tet_intersection_volume(a, vertex_mate) <= 1e-15 * vol(a));
    }
}

TEST_CASE("a tet overlaps each piece of its decomposition in the piece's volume", "[geometry][tet_intersection]") {
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> u(0.05, 1);
    for (int i = 0; i < 200; ++i) {
        const Tet t = random_tet(rng);
        // An interior point: four pieces. A point on face 0: three pieces (the
        // fourth is flat and overlaps nothing).
        const double w[4] = {u(rng), u(rng), u(rng), u(rng)};
        const Vec3 interior = (w[0] * t[0] + w[1] * t[1] + w[2] * t[2] + w[3] * t[3]) / (w[0] + w[1] + w[2] + w[3]);
        const Vec3 on_face = (w[1] * t[1] + w[2] * t[2] + w[3] * t[3]) / (w[1] + w[2] + w[3]);
        for (const Vec3& p : {interior, on_face}) {
            const std::vector<Tet> pieces = split_at(t, p);
            const std::vector<double> v = overlaps(t, pieces);
            for (std::size_t k = 0; k < pieces.size(); ++k) {
                if (p == on_face && k == 0) {  // flat up to the rounding of p: on the plane, so 0
                    CHECK(vol(pieces[k]) <= 1e-14 * vol(t));
                    CHECK(v[k] == 0);
                } else {
                    CHECK(v[k] == Approx(vol(pieces[k])).margin(1e-15 * vol(t)));
                }
                CHECK(tet_intersection_volume(pieces[k], t) == Approx(v[k]).margin(1e-15 * vol(t)));
            }
            CHECK(sum(v) == Approx(vol(t)).epsilon(1e-12));
        }
        // Pieces of pieces against a foreign tet: overlaps are additive
        // (general position, many shared faces).
        const Tet c = random_tet(rng);
        std::vector<Tet> fine;
        for (const Tet& piece : split_at(t, interior))
            for (const Tet& q : split_at(piece, (piece[0] + piece[1] + piece[2] + piece[3]) / 4)) fine.push_back(q);
        CHECK(sum(overlaps(c, fine)) == Approx(tet_intersection_volume(c, t)).margin(1e-13 * vol(t)));
    }
}

TEST_CASE("Kuhn and 5-tet cube decompositions: the overlap matrix sums to the tet volumes", "[geometry][tet_intersection]") {
    const std::vector<Tet> kuhn = tets_of(test::kuhn_cube(1)), five = five_tet_cube();
    REQUIRE(kuhn.size() == 6);
    double total = 0;
    std::vector<double> col(five.size(), 0.0);
    for (const Tet& k : kuhn) {
        const std::vector<double> row = overlaps(k, five);
        CHECK(sum(row) == Approx(1.0 / 6).epsilon(1e-14));
        for (std::size_t j = 0; j < five.size(); ++j) {
            col[j] += row[j];
            CHECK(tet_intersection_volume(five[j], k) == Approx(row[j]).margin(1e-15));
        }
        total += sum(row);
    }
    for (std::size_t j = 0; j < five.size(); ++j) CHECK(col[j] == Approx(vol(five[j])).epsilon(1e-14));
    CHECK(total == Approx(1.0).epsilon(1e-14));
    // Kuhn against itself: the identity times 1/6.
    for (std::size_t i = 0; i < kuhn.size(); ++i)
        for (std::size_t j = 0; j < kuhn.size(); ++j)
            CHECK(tet_intersection_volume(kuhn[i], kuhn[j]) == (i == j ? Approx(1.0 / 6).epsilon(1e-15) : Approx(0.0).margin(1e-16)));
}

TEST_CASE("a tet inside a meshed cube is the sum of its overlaps with the mesh", "[geometry][tet_intersection]") {
    const std::vector<Tet> mesh = tets_of(test::kuhn_cube(3));
    std::mt19937 rng(15);
    for (int i = 0; i < 100; ++i) {
        Tet t = random_tet(rng);
        if (i % 4 == 0) t[0] = Vec3(1.0 / 3, 1.0 / 3, 2.0 / 3);  // on a mesh vertex
        CHECK(sum(overlaps(t, mesh)) == Approx(vol(t)).epsilon(1e-12));
    }
}

TEST_CASE("tet intersection agrees with a Monte Carlo estimate", "[geometry][tet_intersection]") {
    std::mt19937 rng(16);
    std::uniform_real_distribution<double> u(0, 1);
    for (int pair = 0; pair < 12; ++pair) {
        const Tet a = random_tet(rng), b = random_tet(rng);
        const int n = 100000;
        int hits = 0;
        for (int s = 0; s < n; ++s) {
            // Uniform in a: sorted uniforms give Dirichlet(1,1,1,1) weights.
            std::array<double, 3> x = {u(rng), u(rng), u(rng)};
            std::sort(x.begin(), x.end());
            const Vec3 p = x[0] * a[0] + (x[1] - x[0]) * a[1] + (x[2] - x[1]) * a[2] + (1 - x[2]) * a[3];
            const auto w = barycentric_coordinates(b, p);
            hits += *std::min_element(w.begin(), w.end()) >= 0;
        }
        const double f = double(hits) / n, sigma = vol(a) * std::sqrt(f * (1 - f) / n);
        CHECK(tet_intersection_volume(a, b) == Approx(f * vol(a)).margin(5 * sigma + 1e-6));
    }
}

TEST_CASE("tet intersection is scale and translation invariant", "[geometry][tet_intersection]") {
    std::mt19937 rng(17);
    for (int i = 0; i < 300; ++i) {
        const Tet a = random_tet(rng), b = random_tet(rng);
        const double v = tet_intersection_volume(a, b);
        const double tol = 1e-13 * std::max(vol(a), vol(b));
        for (double s : {1e-3, 1e3}) {
            const double vs = tet_intersection_volume(transformed(a, s, Vec3::Zero()), transformed(b, s, Vec3::Zero()));
            CHECK(vs / (s * s * s) == Approx(v).margin(tol));
        }
        // Powers of two scale every rounding error exactly.
        CHECK(tet_intersection_volume(transformed(a, 0x1p-20, Vec3::Zero()), transformed(b, 0x1p-20, Vec3::Zero())) ==
              std::ldexp(v, -60));
        // Far from the origin the inputs themselves are rounded to ~1e-10.
        const Vec3 far(1e6, -2e6, 3e6);
        const double vf = tet_intersection_volume(transformed(a, 1, far), transformed(b, 1, far));
        CHECK(vf == Approx(v).margin(1e-9 * std::max(vol(a), vol(b))));
    }
    // Shared faces stay exact far from the origin too.
    const Vec3 far(1e6 + 0.5, 1e6, -1e6);
    const Tet t = transformed({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, 1, far);
    const Tet mirror = {far + Vec3(0.7, 0.7, 0.7), t[1], t[2], t[3]};
    CHECK(tet_intersection_volume(t, mirror) == 0);
    CHECK(tet_intersection_volume(t, t) == Approx(1.0 / 6).epsilon(1e-9));
}

TEST_CASE("degenerate tets overlap nothing", "[geometry][tet_intersection]") {
    const Tet t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const Tet flat = {Vec3(0, 0, 0.2), Vec3(1, 0, 0.2), Vec3(0, 1, 0.2), Vec3(0.2, 0.2, 0.2)};
    CHECK(tet_intersection_volume(t, flat) == 0);
    CHECK(tet_intersection_volume(flat, t) == 0);
}

TEST_CASE("barycentric coordinates sum to one and reproduce the point", "[geometry][tet_intersection]") {
    std::mt19937 rng(18);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    for (int i = 0; i < 1000; ++i) {
        Tet t = random_tet(rng);
        if (i % 2) t = flipped(t);
        const Vec3 far = i % 3 ? Vec3::Zero() : Vec3(1e6, 1e6, -1e6);
        t = transformed(t, 1, far);
        const Vec3 p = far + Vec3(u(rng), u(rng), u(rng));
        const auto w = barycentric_coordinates(t, p);
        CHECK(w[0] + w[1] + w[2] + w[3] == Approx(1.0).margin(1e-14));
        const Vec3 q = w[0] * (t[0] - far) + w[1] * (t[1] - far) + w[2] * (t[2] - far) + w[3] * (t[3] - far);
        CHECK((q - (p - far)).norm() <= 1e-12);  // differences to p are exact, so far is fine
    }
    // Vertices get unit weights; a face point gets an exactly zero weight.
    const Tet t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
    const auto w = barycentric_coordinates(t, t[2]);
    CHECK(w == std::array<double, 4>{0, 0, 1, 0});
    CHECK(barycentric_coordinates(t, Vec3(0.25, 0.25, 0))[3] == 0);
    CHECK_THROWS_AS(barycentric_coordinates({t[0], t[1], t[2], Vec3(0.5, 0.5, 0)}, Vec3(1, 1, 1)), std::invalid_argument);
}

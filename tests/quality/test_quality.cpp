// Tests of the per-tet quality measures (reference chapter 2, Tables 2.1, 2.2;
// Table 4.1). Expected values are computed by hand or by independent formulas,
// never by the functions under test.
#include <catch2/catch.hpp>

#include <remesh/error.hpp>
#include <remesh/quality.hpp>

#include "quality/dihedral_range.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace remesh;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Measure kAllMeasures[] = {Measure::min_sine, Measure::biased_min_sine, Measure::volume_length,
                                Measure::radius_ratio, Measure::sqrt_radius_ratio};

struct Tet {
    Vec3 p[4];
};

double orient(const Tet& t) { return (t.p[1] - t.p[0]).cross(t.p[2] - t.p[0]).dot(t.p[3] - t.p[0]); }

/// A regular tet with edge 2√2, positively oriented.
Tet equilateral() {
    Tet t{{Vec3(1, 1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1), Vec3(-1, -1, 1)}};
    return t;
}

/// (0,0,0),(1,0,0),(0,1,0),(0,0,1): orientation e1 x e2 . e3 = 1 > 0.
Tet right_corner() { return Tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}}; }

double q(Measure m, const Tet& t, double bias = 0.7) {
    QualityOptions o;
    o.measure = m;
    o.obtuse_bias = bias;
    return tet_quality(o, t.p[0], t.p[1], t.p[2], t.p[3]);
}

/// Independent dihedral angle at edge (i,j): angle between the projections of
/// the two other vertices onto the plane orthogonal to the edge.
double reference_angle(const Tet& t, int i, int j) {
    int other[2], n = 0;
    for (int k = 0; k < 4; ++k)
        if (k != i && k != j) other[n++] = k;
    const Vec3 e = (t.p[j] - t.p[i]).normalized();
    Vec3 x = t.p[other[0]] - t.p[i];
    Vec3 y = t.p[other[1]] - t.p[i];
    x -= x.dot(e) * e;
    y -= y.dot(e) * e;
    return std::acos(std::clamp(x.dot(y) / (x.norm() * y.norm()), -1.0, 1.0));
}

/// A random well-shaped tet: a perturbed regular tet, randomly rotated,
/// scaled (0.5..2) and translated; volume-length quality above 0.3.
Tet random_tet(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (;;) {
        Tet t = equilateral();
        for (auto& p : t.p) p = 0.5 * p + 0.3 * Vec3(u(rng), u(rng), u(rng));
        const Eigen::Quaterniond rot = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
        const double scale = std::exp(std::log(2.0) * u(rng));
        const Vec3 shift(u(rng), u(rng), u(rng));
        for (auto& p : t.p) p = scale * (rot * p) + shift;
        if (orient(t) < 0) std::swap(t.p[0], t.p[1]);
        if (q(Measure::volume_length, t) > 0.3) return t;
    }
}

/// Central finite-difference gradient of f(d).
template <class F>
Vec3 fd_gradient(F f, const Vec3& d, double h = 1e-6) {
    Vec3 g;
    for (int k = 0; k < 3; ++k) {
        Vec3 dp = d, dm = d;
        dp[k] += h;
        dm[k] -= h;
        g[k] = (f(dp) - f(dm)) / (2.0 * h);
    }
    return g;
}

bool gradient_close(const Vec3& analytic, const Vec3& numeric, double rel = 1e-5) {
    return (analytic - numeric).norm() <= rel * std::max(numeric.norm(), 0.1);
}

}  // namespace

TEST_CASE("measure names parse and round-trip", "[quality]") {
    for (Measure m : kAllMeasures) CHECK(parse_measure(measure_name(m)) == m);
    CHECK(std::string(measure_name(Measure::min_sine)) == "minsine");
    CHECK(std::string(measure_name(Measure::biased_min_sine)) == "biasedminsine");
    CHECK(std::string(measure_name(Measure::volume_length)) == "vlrms3");
    CHECK(std::string(measure_name(Measure::radius_ratio)) == "radiusratio");
    CHECK(std::string(measure_name(Measure::sqrt_radius_ratio)) == "sqrtradiusratio");
    CHECK(parse_measure("VLRMS3") == Measure::volume_length);
    CHECK_THROWS_AS(parse_measure("aspect"), OptionError);
    try {
        parse_measure("aspect");
    } catch (const OptionError& e) {
        const std::string what = e.what();
        CHECK(what.find("aspect") != std::string::npos);
        for (Measure m : kAllMeasures) CHECK(what.find(measure_name(m)) != std::string::npos);
    }
    QualityOptions defaults;
    CHECK(defaults.measure == Measure::biased_min_sine);
    CHECK(defaults.obtuse_bias == 0.7);
}

TEST_CASE("equilateral tet has the maximal quality under every measure", "[quality]") {
    const Tet t = equilateral();
    REQUIRE(orient(t) > 0);
    const double sine = 2.0 * std::sqrt(2.0) / 3.0;
    CHECK(q(Measure::min_sine, t) == Approx(sine).epsilon(1e-14));
    CHECK(q(Measure::biased_min_sine, t) == Approx(sine).epsilon(1e-14));  // all angles acute
    CHECK(q(Measure::volume_length, t) == Approx(1.0).epsilon(1e-14));
    CHECK(q(Measure::radius_ratio, t) == Approx(1.0).epsilon(1e-14));
    CHECK(q(Measure::sqrt_radius_ratio, t) == Approx(1.0).epsilon(1e-14));
    for (double angle : dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]))
        CHECK(angle == Approx(std::acos(1.0 / 3.0)).epsilon(1e-14));
    // Edge 2√2: V = (2√2)³ / (6√2) = 8/3.
    CHECK(signed_volume(t.p[0], t.p[1], t.p[2], t.p[3]) == Approx(8.0 / 3.0).epsilon(1e-14));

    // Invariance under rotation, translation and uniform scaling.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 20; ++trial) {
        const Eigen::Quaterniond rot = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
        const double scale = std::pow(10.0, 3.0 * u(rng));
        const Vec3 shift = 100.0 * Vec3(u(rng), u(rng), u(rng));
        Tet moved;
        for (int k = 0; k < 4; ++k) moved.p[k] = scale * (rot * t.p[k]) + shift;
        CHECK(q(Measure::min_sine, moved) == Approx(sine).epsilon(1e-9));
        CHECK(q(Measure::biased_min_sine, moved) == Approx(sine).epsilon(1e-9));
        CHECK(q(Measure::volume_length, moved) == Approx(1.0).epsilon(1e-9));
        CHECK(q(Measure::radius_ratio, moved) == Approx(1.0).epsilon(1e-9));
        CHECK(q(Measure::sqrt_radius_ratio, moved) == Approx(1.0).epsilon(1e-9));
    }
}

TEST_CASE("measures are invariant under similarity transforms and even permutations", "[quality]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 50; ++trial) {
        const Tet t = random_tet(rng);
        const Eigen::Quaterniond rot = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
        const double scale = std::pow(10.0, 2.0 * u(rng));
        const Vec3 shift = 10.0 * Vec3(u(rng), u(rng), u(rng));
        Tet moved, permuted{{t.p[1], t.p[2], t.p[0], t.p[3]}};  // a 3-cycle is even
        for (int k = 0; k < 4; ++k) moved.p[k] = scale * (rot * t.p[k]) + shift;
        for (Measure m : kAllMeasures) {
            CHECK(q(m, moved) == Approx(q(m, t)).epsilon(1e-10));
            CHECK(q(m, permuted) == Approx(q(m, t)).epsilon(1e-12));
        }
    }
}

TEST_CASE("right-corner tet: hand-computed values", "[quality]") {
    const Tet t = right_corner();
    const Vec3 &a = t.p[0], &b = t.p[1], &c = t.p[2], &d = t.p[3];
    CHECK(signed_volume(a, b, c, d) == Approx(1.0 / 6.0).epsilon(1e-15));
    CHECK(signed_volume(b, a, c, d) == Approx(-1.0 / 6.0).epsilon(1e-15));

    // Edges at the corner (0,1),(0,2),(0,3) are right angles; the three edges
    // of the slanted face make arccos(1/√3) with the coordinate planes
    // (normals (0,0,1) and (1,1,1)/√3).
    const auto angles = dihedral_angles(a, b, c, d);
    const double slanted = std::acos(1.0 / std::sqrt(3.0));  // 54.7356...°
    CHECK(angles[0] == Approx(kPi / 2).epsilon(1e-15));
    CHECK(angles[1] == Approx(kPi / 2).epsilon(1e-15));
    CHECK(angles[2] == Approx(kPi / 2).epsilon(1e-15));
    CHECK(angles[3] == Approx(slanted).epsilon(1e-14));
    CHECK(angles[4] == Approx(slanted).epsilon(1e-14));
    CHECK(angles[5] == Approx(slanted).epsilon(1e-14));
    CHECK(angles[3] * 180.0 / kPi == Approx(54.735610317245345).epsilon(1e-14));

    // min sine = sin(arccos(1/√3)) = √(2/3); no angle is obtuse, so the biased
    // measure is the same.
    CHECK(q(Measure::min_sine, t) == Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-14));
    CHECK(q(Measure::biased_min_sine, t) == Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-14));
    // ℓrms² = (3·1 + 3·2)/6 = 3/2, V = 1/6: 6√2 V / ℓrms³ = √2 (2/3)^(3/2) = 4/(3√3).
    CHECK(q(Measure::volume_length, t) == Approx(4.0 / (3.0 * std::sqrt(3.0))).epsilon(1e-14));
    // r_in = 3V/ΣA = (1/2)/(3/2 + √3/2) = 1/(3+√3); R = √3/2 (circumcentre (½,½,½)).
    // 3 r_in / R = √3 - 1.
    CHECK(q(Measure::radius_ratio, t) == Approx(std::sqrt(3.0) - 1.0).epsilon(1e-14));
    CHECK(q(Measure::sqrt_radius_ratio, t) == Approx(std::sqrt(std::sqrt(3.0) - 1.0)).epsilon(1e-14));

    // The six per-angle functions: sines 1,1,1,√(2/3),√(2/3),√(2/3).
    QualityOptions o;
    o.measure = Measure::min_sine;
    double values[6];
    Vec3 grads[6];
    REQUIRE(quality_functions(o, a, b, c, d, values, grads) == 6);
    for (int e = 0; e < 3; ++e) CHECK(values[e] == Approx(1.0).epsilon(1e-15));
    for (int e = 3; e < 6; ++e) CHECK(values[e] == Approx(std::sqrt(2.0 / 3.0)).epsilon(1e-14));
    o.measure = Measure::volume_length;
    CHECK(quality_functions(o, a, b, c, d, values, grads) == 1);
    CHECK(values[0] == Approx(4.0 / (3.0 * std::sqrt(3.0))).epsilon(1e-14));
    // ∇V = (b-a)x(c-a)/6 = (0,0,1/6): moving d up grows the volume.
    // ∇q = 6√2 (∇V/ℓ³ - 3V ∇ℓ/ℓ⁴) with ∇ℓ = ((d-a)+(d-b)+(d-c))/(6ℓ) = (-1,-1,3)/(6ℓ).
    const double l = std::sqrt(1.5);
    const Vec3 expected = 6.0 * std::sqrt(2.0) *
                          (Vec3(0, 0, 1.0 / 6.0) / (l * l * l) - (0.5 / (l * l * l * l)) * Vec3(-1, -1, 3) / (6.0 * l));
    CHECK((grads[0] - expected).norm() < 1e-14);
}

TEST_CASE("inversion flips the sign, degeneracy gives zero", "[quality]") {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 30; ++trial) {
        const Tet t = random_tet(rng);
        const Tet inv{{t.p[1], t.p[0], t.p[2], t.p[3]}};
        for (Measure m : kAllMeasures) {
            const double good = q(m, t);
            CHECK(good > 0.0);
            CHECK(q(m, inv) < 0.0);
            // The smooth measures are odd under inversion. (For the sine
            // measures the most negative sine of the inverted tet is minus the
            // largest sine, not minus the smallest.)
            if (m == Measure::volume_length || m == Measure::radius_ratio || m == Measure::sqrt_radius_ratio)
                CHECK(q(m, inv) == Approx(-good).epsilon(1e-12));
        }
        // Inversion leaves the (unsigned) dihedral angles alone.
        const auto a1 = dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]);
        const auto a2 = dihedral_angles(inv.p[0], inv.p[1], inv.p[2], inv.p[3]);
        // Swapping vertices 0 and 1 maps edge (0,2)<->(1,2), (0,3)<->(1,3).
        CHECK(a2[0] == Approx(a1[0]).epsilon(1e-12));
        CHECK(a2[1] == Approx(a1[3]).epsilon(1e-12));
        CHECK(a2[2] == Approx(a1[4]).epsilon(1e-12));
        CHECK(a2[5] == Approx(a1[5]).epsilon(1e-12));
    }
    // Coplanar (flat) tet and a tet with a repeated vertex.
    const Tet flat{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.3, 0.4, 0)}};
    const Tet repeated{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0)}};
    for (Measure m : kAllMeasures) {
        CHECK(q(m, flat) == 0.0);
        CHECK(q(m, repeated) == 0.0);
        QualityOptions o;
        o.measure = m;
        const Vec3 g = tet_quality_gradient(o, repeated.p[0], repeated.p[1], repeated.p[2], repeated.p[3]);
        CHECK(std::isfinite(g.norm()));
        for (double angle : dihedral_angles(repeated.p[0], repeated.p[1], repeated.p[2], repeated.p[3]))
            CHECK(std::isfinite(angle));
    }
    CHECK(signed_volume(flat.p[0], flat.p[1], flat.p[2], flat.p[3]) == 0.0);
}

TEST_CASE("radius ratio gradient vanishes on a degenerate tet, its square root's does not", "[quality]") {
    // §2.1.4: the motivation for the square root of the radius ratio.
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0.3, 0.3, 0.0);
    QualityOptions o;
    o.measure = Measure::radius_ratio;
    CHECK(tet_quality_gradient(o, a, b, c, d).norm() == 0.0);
    o.measure = Measure::sqrt_radius_ratio;
    const Vec3 g = tet_quality_gradient(o, a, b, c, d);
    CHECK(g.z() > 0.1);  // lifting d above abc helps
    o.measure = Measure::volume_length;
    CHECK(tet_quality_gradient(o, a, b, c, d).z() > 0.1);
}

TEST_CASE("the obtuse bias applies only to obtuse dihedral angles", "[quality]") {
    // A low cap: equilateral base, apex close to the base's centroid. The base
    // edges have small angles, the apex edges obtuse ones.
    const double s3 = std::sqrt(3.0);
    Tet cap{{Vec3(1, 0, 0), Vec3(-0.5, s3 / 2, 0), Vec3(-0.5, -s3 / 2, 0), Vec3(0.05, 0.02, 0.25)}};
    REQUIRE(orient(cap) > 0);
    const int ev[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    int obtuse = 0;
    for (double bias : {0.7, 0.75, 0.5}) {
        double expected_min = 1e300, expected_biased = 1e300;
        QualityOptions o;
        o.measure = Measure::biased_min_sine;
        o.obtuse_bias = bias;
        double values[6];
        Vec3 grads[6];
        REQUIRE(quality_functions(o, cap.p[0], cap.p[1], cap.p[2], cap.p[3], values, grads) == 6);
        obtuse = 0;
        for (int e = 0; e < 6; ++e) {
            const double angle = reference_angle(cap, ev[e][0], ev[e][1]);
            const bool is_obtuse = angle > kPi / 2;
            obtuse += is_obtuse;
            const double biased = (is_obtuse ? bias : 1.0) * std::sin(angle);
            CHECK(values[e] == Approx(biased).epsilon(1e-12));
            expected_min = std::min(expected_min, std::sin(angle));
            expected_biased = std::min(expected_biased, biased);
        }
        CHECK(q(Measure::min_sine, cap) == Approx(expected_min).epsilon(1e-12));
        CHECK(q(Measure::biased_min_sine, cap, bias) == Approx(expected_biased).epsilon(1e-12));
        // The obtuse sines are ~1.7x the acute ones here: only a strong bias
        // makes an obtuse angle the worst.
        if (bias < 0.55)
            CHECK(q(Measure::biased_min_sine, cap, bias) < q(Measure::min_sine, cap));
        else
            CHECK(q(Measure::biased_min_sine, cap, bias) == q(Measure::min_sine, cap));
    }
    CHECK(obtuse == 3);  // the three apex edges
    // No obtuse angle (right-corner: three exact right angles): bias has no effect.
    CHECK(q(Measure::biased_min_sine, right_corner(), 0.1) == q(Measure::min_sine, right_corner()));
}

TEST_CASE("dihedral angles agree with an independent computation", "[quality]") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int ev[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    QualityOptions o;
    o.measure = Measure::min_sine;
    for (int trial = 0; trial < 200; ++trial) {
        // Arbitrary (not necessarily well-shaped) tets.
        Tet t{{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)),
               Vec3(u(rng), u(rng), u(rng))}};
        if (std::abs(orient(t)) < 1e-3) continue;
        const auto angles = dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]);
        double sum = 0.0, values[6];
        Vec3 grads[6];
        quality_functions(o, t.p[0], t.p[1], t.p[2], t.p[3], values, grads);
        const double sign = orient(t) > 0 ? 1.0 : -1.0;
        for (int e = 0; e < 6; ++e) {
            CHECK(angles[e] * 180.0 / kPi == Approx(reference_angle(t, ev[e][0], ev[e][1]) * 180.0 / kPi).margin(1e-9));
            CHECK(angles[e] >= 0.0);
            CHECK(angles[e] <= kPi);
            // The Table 2.1 sine is the signed sine of the angle.
            CHECK(values[e] == Approx(sign * std::sin(angles[e])).margin(1e-12));
            sum += angles[e];
        }
        // The dihedral angles of a tet sum to between 2π and 3π.
        CHECK(sum > 2.0 * kPi);
        CHECK(sum < 3.0 * kPi);
    }
}

TEST_CASE("gradients match central finite differences", "[quality]") {
    std::mt19937 rng(12345);
    int checked_min = 0, checked_functions = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const Tet t = random_tet(rng);
        const Vec3 &a = t.p[0], &b = t.p[1], &c = t.p[2], &d = t.p[3];
        for (Measure m : kAllMeasures) {
            QualityOptions o;
            o.measure = m;
            double values[6];
            Vec3 grads[6];
            const int n = quality_functions(o, a, b, c, d, values, grads);
            REQUIRE(n == ((m == Measure::min_sine || m == Measure::biased_min_sine) ? 6 : 1));
            const auto angles = dihedral_angles(a, b, c, d);
            bool near_right = false;
            for (double angle : angles) near_right |= std::abs(angle - kPi / 2) < 1e-4;
            // Each smooth function separately.
            for (int i = 0; i < n; ++i) {
                if (m == Measure::biased_min_sine && near_right) continue;  // bias switches at 90°
                auto f = [&](const Vec3& x) {
                    double v[6];
                    Vec3 g[6];
                    quality_functions(o, a, b, c, x, v, g);
                    return v[i];
                };
                const Vec3 fd = fd_gradient(f, d);
                INFO("measure " << measure_name(m) << " function " << i << " trial " << trial);
                CHECK(gradient_close(grads[i], fd));
                ++checked_functions;
            }
            // The gradient of the measure itself, away from kinks.
            double sorted[6];
            std::copy(values, values + n, sorted);
            std::sort(sorted, sorted + n);
            if (n > 1 && sorted[1] - sorted[0] < 1e-4) continue;
            if (m == Measure::biased_min_sine && near_right) continue;
            auto f = [&](const Vec3& x) { return tet_quality(o, a, b, c, x); };
            const Vec3 fd = fd_gradient(f, d);
            const Vec3 g = tet_quality_gradient(o, a, b, c, d);
            INFO("measure " << measure_name(m) << " trial " << trial);
            CHECK(gradient_close(g, fd));
            CHECK(tet_quality(o, a, b, c, d) == Approx(sorted[0]).epsilon(1e-15));
            ++checked_min;
        }
    }
    CHECK(checked_min >= 500);
    CHECK(checked_functions >= 150 * 14);
}

TEST_CASE("gradients near degeneracy and inversion stay accurate", "[quality]") {
    // Flattening tets (small but nonzero volume) and inverted tets: the
    // functions are smooth through V = 0 (§2.1) so the gradients must still match.
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 100; ++trial) {
        const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.4, 0.9, 0);
        const Vec3 d(0.3 + 0.3 * u(rng), 0.3 + 0.3 * u(rng), 0.05 * u(rng));
        if (std::abs(d.z()) < 1e-3) continue;
        for (Measure m : {Measure::volume_length, Measure::sqrt_radius_ratio, Measure::radius_ratio}) {
            QualityOptions o;
            o.measure = m;
            auto f = [&](const Vec3& x) { return tet_quality(o, a, b, c, x); };
            INFO("measure " << measure_name(m) << " trial " << trial);
            CHECK(gradient_close(tet_quality_gradient(o, a, b, c, d), fd_gradient(f, d, 1e-7), 1e-4));
        }
        QualityOptions o;
        o.measure = Measure::min_sine;
        double values[6];
        Vec3 grads[6];
        quality_functions(o, a, b, c, d, values, grads);
        for (int i = 0; i < 6; ++i) {
            auto f = [&](const Vec3& x) {
                double v[6];
                Vec3 g[6];
                quality_functions(o, a, b, c, x, v, g);
                return v[i];
            };
            INFO("sine " << i << " trial " << trial);
            CHECK(gradient_close(grads[i], fd_gradient(f, d, 1e-7), 1e-4));
        }
    }
}

TEST_CASE("thresholds of Table 4.1", "[quality]") {
    const double deg[7] = {1, 5, 10, 15, 25, 35, 45};
    for (Measure m : {Measure::min_sine, Measure::biased_min_sine}) {
        const auto t = thresholded_mean_thresholds(m);
        for (int i = 0; i < 7; ++i) CHECK(t[i] == Approx(std::sin(deg[i] * kPi / 180.0)).epsilon(1e-15));
        CHECK(t[6] == Approx(std::sqrt(0.5)).epsilon(1e-15));
    }
    for (Measure m : {Measure::volume_length, Measure::radius_ratio, Measure::sqrt_radius_ratio}) {
        const auto t = thresholded_mean_thresholds(m);
        for (int i = 0; i < 7; ++i) CHECK(t[i] == Approx(0.1 * (i + 1)).epsilon(1e-15));
    }
}

TEST_CASE("tet_measures agrees with the single-measure functions", "[quality]") {
    std::mt19937 rng(21);
    for (int trial = 0; trial < 50; ++trial) {
        const Tet t = random_tet(rng);
        for (double bias : {0.7, 0.75}) {
            const TetMeasures m = tet_measures(t.p[0], t.p[1], t.p[2], t.p[3], bias);
            for (Measure mm : kAllMeasures) CHECK(m.get(mm) == q(mm, t, bias));
            CHECK(m.volume == Approx(orient(t) / 6.0).epsilon(1e-14));
            const auto angles = dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]);
            for (int e = 0; e < 6; ++e) CHECK(m.dihedral[e] == angles[e]);
        }
    }
}

TEST_CASE("DihedralRange::contains answers as the atan2 angles do, at the range's ends too", "[quality]") {
    // The reference: dihedral_angles compared with the range directly.
    auto reference = [](const Tet& t, double lo, double hi) {
        const auto a = dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]);
        return *std::min_element(a.begin(), a.end()) >= lo && *std::max_element(a.begin(), a.end()) <= hi;
    };
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Tet> tets = {equilateral(),
                             Tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}},   // 90° and 54.7°
                             Tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 1)}},   // Kuhn: 45°, 60°, 90°
                             Tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 1e-9)}},  // sliver
                             Tet{{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0)}}};   // a zero-area face
    for (int i = 0; i < 300; ++i) {
        Tet t;
        for (auto& p : t.p) p = Vec3(u(rng), u(rng), u(rng));
        if (i % 3 == 0) t.p[3] = 0.5 * (t.p[0] + t.p[1]) + 1e-6 * Vec3(u(rng), u(rng), u(rng));  // nearly flat
        tets.push_back(t);
    }
    const QualityOptions opt;
    long checked = 0;
    for (const Tet& t : tets) {
        const auto a = dihedral_angles(t.p[0], t.p[1], t.p[2], t.p[3]);
        std::vector<double> ends = {0.0, 0.3, 0.5, 1.0, 2.0, 2.6, kPi};
        for (double x : a)  // exactly at each angle and one ulp either side
            for (double y : {x, std::nextafter(x, 0.0), std::nextafter(x, 4.0)}) ends.push_back(y);
        for (double lo : ends)
            for (double hi : ends) {
                if (lo > hi) continue;
                INFO("tet " << checked << " lo " << lo << " hi " << hi);
                REQUIRE(DihedralRange(lo, hi).contains(opt, t.p[0], t.p[1], t.p[2], t.p[3]) == reference(t, lo, hi));
                ++checked;
            }
    }
    CHECK(checked > 50000);
}

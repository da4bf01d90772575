// Anisotropic quality (reference ch. 7, §7.1): measures of the isotropic
// image of a tet, chain-rule gradients, isotropic-space angles and lengths.
#include <catch2/catch.hpp>

#include <remesh/error.hpp>
#include <remesh/quality.hpp>
#include <remesh/tensor_field.hpp>

#include <Eigen/LU>
#include <cmath>
#include <random>

using namespace remesh;

namespace {

const Measure kAllMeasures[] = {Measure::min_sine, Measure::biased_min_sine, Measure::volume_length,
                                Measure::radius_ratio, Measure::sqrt_radius_ratio};

/// A regular tet with edge 2√2 centred at the origin, positively oriented.
std::array<Vec3, 4> equilateral() { return {Vec3(1, 1, 1), Vec3(-1, 1, -1), Vec3(1, -1, -1), Vec3(-1, -1, 1)}; }

Mat3 random_spd(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Mat3 a;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) a(i, j) = u(rng);
    return a * a.transpose() + 0.5 * Mat3::Identity();
}

/// The fields exercised everywhere: constant ones and every varying built-in.
std::vector<std::pair<std::string, TensorField>> fields() {
    std::mt19937 rng(7);
    Mat3 wobble_base = random_spd(rng);
    return {
        {"stretch x 3", TensorField::stretch(0, 3.0)},
        {"constant spd", TensorField::constant(random_spd(rng))},
        {"scale-center", TensorField::scale_center(Vec3(0.1, -0.2, 0.3))},
        {"sink", TensorField::sink(Vec3(-2.0, 0.5, 0.25))},
        {"swirl", TensorField::swirl(Vec3(1.5, -1.0, 2.0))},
        {"sine along", TensorField::sine(3.0, 0.25, 1.0, true)},
        {"sine normal", TensorField::sine(2.0, 0.3, 0.7, false)},
        {"callback", TensorField::from_function(
                         [wobble_base](const Vec3& x) {
                             return Mat3(wobble_base + Vec3(1 + 0.5 * std::sin(2 * x.x()), 1 + x.y() * x.y(),
                                                            1.5 + 0.3 * std::cos(x.z()))
                                                           .asDiagonal()
                                                           .toDenseMatrix());
                         },
                         "wobble")},
    };
}

}  // namespace

TEST_CASE("an equilateral tet mapped by E^-1 scores 1 in isotropic space", "[aniso][quality]") {
    const double ideal_angle = std::acos(1.0 / 3.0);
    for (const auto& [name, field] : fields()) {
        INFO(name);
        // Physical tet p_i = c + E(c)^-1 (P_i − P̄): its barycenter is c, so E is
        // evaluated exactly there and its image is the equilateral P (translated).
        const Vec3 c(0.3, -0.4, 0.7);
        const Mat3 Einv = field(c).inverse();
        const auto P = equilateral();
        std::array<Vec3, 4> p;
        for (int i = 0; i < 4; ++i) p[i] = c + Einv * (0.1 * P[i]);
        QualityOptions o;
        o.tensor = field;
        o.measure = Measure::volume_length;
        CHECK(tet_quality(o, p[0], p[1], p[2], p[3]) == Approx(1.0).epsilon(1e-10));
        o.measure = Measure::radius_ratio;
        CHECK(tet_quality(o, p[0], p[1], p[2], p[3]) == Approx(1.0).epsilon(1e-10));
        o.measure = Measure::min_sine;
        CHECK(tet_quality(o, p[0], p[1], p[2], p[3]) == Approx(2.0 * std::sqrt(2.0) / 3.0).epsilon(1e-10));
        for (double a : dihedral_angles(o, p[0], p[1], p[2], p[3])) CHECK(a == Approx(ideal_angle).epsilon(1e-10));
        const TetMeasures m = tet_measures(o, p[0], p[1], p[2], p[3]);
        CHECK(m.volume_length == Approx(1.0).epsilon(1e-10));
        CHECK(m.volume == Approx(signed_volume(p[0], p[1], p[2], p[3])).epsilon(1e-14));  // physical volume
        // Without the tensor the same tet is not equilateral (unless E ∝ I).
        if (name != "scale-center") {
            QualityOptions iso;
            iso.measure = Measure::volume_length;
            CHECK(tet_quality(iso, p[0], p[1], p[2], p[3]) < 0.999);
        }
    }
}

TEST_CASE("anisotropic gradients match finite differences for every measure", "[aniso][quality][gradient]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int checked = 0;
    for (const auto& [name, field] : fields()) {
        for (Measure m : kAllMeasures) {
            QualityOptions o;
            o.measure = m;
            o.tensor = field;
            for (int trial = 0; trial < 12; ++trial) {
                INFO(name << " " << measure_name(m) << " trial " << trial);
                // A perturbed regular tet of size ~0.3 somewhere in [-1.5, 1.5]^3.
                const Vec3 c(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
                std::array<Vec3, 4> p = equilateral();
                for (auto& x : p) x = c + 0.12 * (x + 0.3 * Vec3(u(rng), u(rng), u(rng)));
                double values[6];
                Vec3 grads[6];
                const int n = quality_functions(o, p[0], p[1], p[2], p[3], values, grads);
                // The functions' minimum is the quality.
                double mn = values[0];
                for (int i = 1; i < n; ++i) mn = std::min(mn, values[i]);
                CHECK(mn == Approx(tet_quality(o, p[0], p[1], p[2], p[3])).epsilon(1e-12));
                // Central differences of each function in d (the moving vertex).
                const double h = 1e-6;
                for (int k = 0; k < 3; ++k) {
                    Vec3 dp = p[3], dm = p[3];
                    dp[k] += h;
                    dm[k] -= h;
                    double vp[6], vm[6];
                    Vec3 g[6];
                    REQUIRE(quality_functions(o, p[0], p[1], p[2], dp, vp, g) == n);
                    REQUIRE(quality_functions(o, p[0], p[1], p[2], dm, vm, g) == n);
                    for (int i = 0; i < n; ++i) {
                        // A biased sine whose angle crosses 90° inside the stencil is not smooth there.
                        if ((m == Measure::biased_min_sine) && std::abs(vp[i] - vm[i]) > 0.2) continue;
                        const double fd = (vp[i] - vm[i]) / (2 * h);
                        const double scale = std::max(1.0, grads[i].norm());
                        CHECK(grads[i][k] == Approx(fd).margin(2e-5 * scale));
                        ++checked;
                    }
                }
                // And the gradient of the quality is that of the smallest function.
                const Vec3 g = tet_quality_gradient(o, p[0], p[1], p[2], p[3]);
                int best = 0;
                for (int i = 1; i < n; ++i)
                    if (values[i] < values[best]) best = i;
                CHECK((g - grads[best]).norm() == Approx(0.0).margin(1e-12));
            }
        }
    }
    CHECK(checked > 1000);
}

TEST_CASE("without a tensor the quality code is the isotropic one, bit for bit", "[aniso][quality][regression]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (Measure m : kAllMeasures) {
        QualityOptions iso;
        iso.measure = m;
        QualityOptions empty = iso;
        empty.tensor = TensorField{};  // explicitly empty: isotropic
        REQUIRE(!empty.tensor);
        for (int trial = 0; trial < 50; ++trial) {
            std::array<Vec3, 4> p = equilateral();
            for (auto& x : p) x += 0.6 * Vec3(u(rng), u(rng), u(rng)) + Vec3(100.0, -50.0, 3.0);
            CHECK(tet_quality(empty, p[0], p[1], p[2], p[3]) == tet_quality(iso, p[0], p[1], p[2], p[3]));
            CHECK(dihedral_angles(empty, p[0], p[1], p[2], p[3]) == dihedral_angles(p[0], p[1], p[2], p[3]));
            const TetMeasures a = tet_measures(empty, p[0], p[1], p[2], p[3]);
            const TetMeasures b = tet_measures(p[0], p[1], p[2], p[3], iso.obtuse_bias);
            CHECK(a.volume_length == b.volume_length);
            CHECK(a.biased_min_sine == b.biased_min_sine);
            CHECK(a.dihedral == b.dihedral);
            double v1[6], v2[6];
            Vec3 g1[6], g2[6];
            const int n = quality_functions(empty, p[0], p[1], p[2], p[3], v1, g1);
            REQUIRE(quality_functions(iso, p[0], p[1], p[2], p[3], v2, g2) == n);
            for (int i = 0; i < n; ++i) {
                CHECK(v1[i] == v2[i]);
                CHECK(g1[i] == g2[i]);
            }
        }
    }
}

TEST_CASE("isotropic-space angles and lengths of a stretched tet", "[aniso][quality]") {
    // The corner tet squashed by 1/3 along x is the corner tet under diag(3,1,1).
    const Vec3 a(0, 0, 0), b(1.0 / 3.0, 0, 0), c(0, 1, 0), d(0, 0, 1);
    QualityOptions o;
    o.tensor = TensorField::stretch(0, 3.0);
    const auto iso = dihedral_angles(o, a, b, c, d);
    const auto ref = dihedral_angles(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
    for (int e = 0; e < 6; ++e) CHECK(iso[e] == Approx(ref[e]).epsilon(1e-12));
    CHECK(tensor_length(o.tensor, a, b) == Approx(1.0).epsilon(1e-15));
    CHECK(tensor_length(o.tensor, c, d) == Approx(std::sqrt(2.0)).epsilon(1e-15));
    CHECK(tensor_length(TensorField{}, a, b) == Approx(1.0 / 3.0).epsilon(1e-15));
    // A varying field uses the midpoint: scale-center at the origin, midpoint at distance 1.5.
    const TensorField sc = TensorField::scale_center();
    CHECK(tensor_length(sc, Vec3(1, 0, 0), Vec3(2, 0, 0)) == Approx(1.0 / 2.0).epsilon(1e-15));
}

TEST_CASE("built-in tensor fields follow the reference's formulas", "[aniso][field]") {
    const Vec3 x(0.3, -0.4, 1.2);  // |x| = 1.3
    const double r = x.norm();
    const Vec3 u = x / r;
    const double s = 1.0 + std::sqrt(r);
    const Mat3 uu = u * u.transpose();
    CHECK((TensorField::stretch(0, 3.0)(x) - Mat3(Vec3(3, 1, 1).asDiagonal())).norm() == Approx(0).margin(1e-15));
    CHECK((TensorField::scale_center()(x) - Mat3::Identity() / (r + 0.5)).norm() == Approx(0).margin(1e-15));
    // Sink: eigenvalue 1 along the radius, S_s across; swirl: the opposite.
    const Mat3 sink = TensorField::sink()(x), swirl = TensorField::swirl()(x);
    CHECK((sink * u - u).norm() == Approx(0).margin(1e-14));
    CHECK((sink - (uu + s * (Mat3::Identity() - uu))).norm() == Approx(0).margin(1e-14));
    CHECK((swirl * u - s * u).norm() == Approx(0).margin(1e-14));
    CHECK((TensorField::sink()(Vec3::Zero()) - Mat3::Identity()).norm() == 0.0);
    // Sine along the wave z = A sin(2πx/L): E scales the tangent by S.
    const double A = 0.25, L = 1.0, S = 3.0;
    const Vec3 t = Vec3(1, 0, A * 2 * M_PI / L * std::cos(2 * M_PI * x.x() / L)).normalized();
    CHECK((TensorField::sine(S, A, L, true)(x) * t - S * t).norm() == Approx(0).margin(1e-14));
    CHECK((TensorField::sine(S, A, L, false)(x) * t - t).norm() == Approx(0).margin(1e-14));
    for (const auto& [name, f] : fields()) {
        INFO(name);
        CHECK(tensor_problem(f(x)).empty());
    }
    CHECK(TensorField::stretch(0, 3.0).is_constant());
    CHECK(!TensorField::sink().is_constant());
}

TEST_CASE("bad tensors are rejected with the reason", "[aniso][field]") {
    Mat3 nonsym = Mat3::Identity();
    nonsym(0, 1) = 0.5;
    CHECK_THROWS_WITH(TensorField::constant(nonsym), Catch::Contains("not symmetric"));
    CHECK_THROWS_WITH(TensorField::constant(Mat3(Vec3(1, -1, 1).asDiagonal())), Catch::Contains("not positive definite"));
    CHECK_THROWS_AS(TensorField::stretch(3, 2.0), OptionError);
    CHECK_THROWS_AS(TensorField::stretch(0, 0.0), OptionError);
    CHECK_THROWS_AS(TensorField::sine(-1.0), OptionError);
    CHECK_THROWS_AS(TensorField::from_function({}), OptionError);
}

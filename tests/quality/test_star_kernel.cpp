// The star kernel (quality/star_kernel.hpp) must give quality_functions'
// numbers bit for bit: smoothing's results, and so every schedule's output,
// depend on it. Random stars of every size around a lane boundary, plus the
// degenerate cases the scalar code branches on (zero-area faces, a moving
// vertex on a face's plane, right and obtuse angles near the bias test).
#include <catch2/catch.hpp>

#include "quality/star_kernel.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

using namespace remesh;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

struct Star {
    std::vector<OppositeFace> faces;
    Vec3 d;
};

Star random_star(std::mt19937& rng, int n, bool degenerate) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 5);
    auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    Star s;
    s.d = point();
    for (int i = 0; i < n; ++i) {
        Vec3 a = point(), b = point(), c = point();
        if (degenerate) {
            switch (pick(rng)) {
                case 0: c = a; break;                       // zero-area fixed face
                case 1: c = 0.5 * (a + b); break;           // collinear fixed face
                case 2: a = s.d; break;                     // d on a vertex: three faces vanish
                case 3: c = s.d + (b - a); break;           // d coplanar-ish with abc
                case 4: a = Vec3(0, 0, 0), b = Vec3(1, 0, 0), c = Vec3(0, 1, 0), s.d = Vec3(0, 0, 1); break;  // right angles
                default: break;
            }
        }
        OppositeFace f;
        prepare_opposite_face(a, b, c, f);
        s.faces.push_back(f);
    }
    return s;
}

void check_star(const QualityOptions& qo, const Star& s) {
    StarFaces soa;
    soa.assign(s.faces);
    const int n = static_cast<int>(s.faces.size());
    std::vector<double> values(6 * n + 6, 7.0), expected(6);
    std::vector<Vec3> gradients(6 * n + 6, Vec3::Constant(7.0)), expected_g(6);
    star_sine_functions(qo, soa, s.d, values.data(), gradients.data());
    double worst = INFINITY;
    for (int t = 0; t < n; ++t) {
        REQUIRE(quality_functions(qo, s.faces[t], s.d, expected.data(), expected_g.data()) == 6);
        for (int e = 0; e < 6; ++e) {
            INFO("tet " << t << " of " << n << ", edge " << e << ": " << values[6 * t + e] << " vs " << expected[e]);
            REQUIRE(same_bits(values[6 * t + e], expected[e]));
            for (int k = 0; k < 3; ++k) REQUIRE(same_bits(gradients[6 * t + e][k], expected_g[e][k]));
        }
        const double q = tet_quality(qo, s.faces[t], s.d);
        worst = std::min(worst, q);
    }
    // The trial form: the first tet at or below the floor, or all of them.
    for (double floor : {-double(INFINITY), worst - 1e-9, worst, 0.5 * (worst + 1.0)}) {
        double q = 0.0;
        std::vector<double> tv(6 * n + 6);
        std::vector<Vec3> tg(6 * n + 6);
        const int first = star_sine_trial(qo, soa, s.d, floor, q, tv.data(), tg.data());
        int expected_first = -1;
        for (int t = 0; t < n && expected_first < 0; ++t)
            if (tet_quality(qo, s.faces[t], s.d) <= floor) expected_first = t;
        REQUIRE(first == expected_first);
        if (first >= 0) {
            REQUIRE(same_bits(q, tet_quality(qo, s.faces[first], s.d)));
        } else {
            REQUIRE(same_bits(q, worst));
            for (int i = 0; i < 6 * n; ++i) {
                REQUIRE(same_bits(tv[i], values[i]));
                for (int k = 0; k < 3; ++k) REQUIRE(same_bits(tg[i][k], gradients[i][k]));
            }
        }
    }
}

}  // namespace

TEST_CASE("star kernel: bit-identical to quality_functions for the sine measures", "[quality]") {
    if (!kSimdKernels) {
        WARN("scalar build: no SIMD kernels to compare");
        return;
    }
    std::mt19937 rng(20261214);
    for (Measure m : {Measure::min_sine, Measure::biased_min_sine}) {
        QualityOptions qo;
        qo.measure = m;
        REQUIRE(star_kernel_applies(qo));
        for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 16, 17, 33})
            for (int rep = 0; rep < 60; ++rep) check_star(qo, random_star(rng, n, rep % 3 == 0));
    }
}

TEST_CASE("star kernel: not used for the other measures or a tensor", "[quality]") {
    QualityOptions qo;
    for (Measure m : {Measure::volume_length, Measure::radius_ratio, Measure::sqrt_radius_ratio}) {
        qo.measure = m;
        REQUIRE_FALSE(star_kernel_applies(qo));
    }
    qo.measure = Measure::min_sine;
    qo.tensor = TensorField::constant(Mat3::Identity());
    REQUIRE_FALSE(star_kernel_applies(qo));
}

TEST_CASE("star kernel: an empty star writes nothing", "[quality]") {
    StarFaces soa;
    soa.assign({});
    REQUIRE(soa.size() == 0);
    double v = 7.0, q = 0.0;
    Vec3 g = Vec3::Zero();
    QualityOptions qo;
    star_sine_functions(qo, soa, Vec3::Zero(), &v, &g);
    REQUIRE(v == 7.0);
    REQUIRE(star_sine_trial(qo, soa, Vec3::Zero(), 0.0, q, &v, &g) == -1);
    REQUIRE(q == INFINITY);
}

TEST_CASE("tet_min_sine: bit-identical to the scalar (biased) min sine", "[quality]") {
    if (!kSimdKernels) {
        WARN("scalar build: no SIMD kernels to compare");
        return;
    }
    std::mt19937 rng(1214);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 7);
    auto point = [&] { return Vec3(u(rng), u(rng), u(rng)); };
    for (int rep = 0; rep < 20000; ++rep) {
        Vec3 p[4] = {point(), point(), point(), point()};
        switch (pick(rng)) {
            case 0: p[3] = p[0]; break;                         // two vertices coincide
            case 1: p[2] = 0.5 * (p[0] + p[1]); break;          // collinear face
            case 2: p[3] = p[0] + (p[1] - p[0]) + (p[2] - p[0]); break;  // flat
            case 3:  // a Kuhn tet: right angles
                p[0] = Vec3(0, 0, 0), p[1] = Vec3(1, 0, 0), p[2] = Vec3(1, 1, 0), p[3] = Vec3(1, 1, 1);
                break;
            default: break;
        }
        for (double bias : {0.75, 1.0}) {
            const TetMeasures m = tet_measures(p[0], p[1], p[2], p[3], bias);
            INFO("rep " << rep);
            REQUIRE(same_bits(tet_min_sine(p[0], p[1], p[2], p[3], false, bias), m.min_sine));
            REQUIRE(same_bits(tet_min_sine(p[0], p[1], p[2], p[3], true, bias), m.biased_min_sine));
        }
    }
}

#include <catch2/catch.hpp>

#include <remesh/predicates.hpp>

#include <cmath>
#include <random>

using namespace remesh;

TEST_CASE("orient3d follows the CGAL/TetGen convention", "[geometry][predicates]") {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), d(0, 0, 1);
    CHECK(orient3d(a, b, c, d) == 1);  // (b-a)x(c-a).(d-a) = 1 > 0
    CHECK(orient3d(b, a, c, d) == -1);
    CHECK(orient3d(a, b, c, Vec3(0.3, 0.3, 0)) == 0);
}

TEST_CASE("orient3d is exact on nearly and exactly degenerate inputs", "[geometry][predicates]") {
    // Points on the plane x + y + z = 1 built from binary fractions: exactly coplanar.
    const Vec3 a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
    CHECK(orient3d(a, b, c, Vec3(0.25, 0.25, 0.5)) == 0);
    CHECK(orient3d(a, b, c, Vec3(0.125, 0.375, 0.5)) == 0);
    // One ulp off the plane: the sign must be exact, not zero.
    const double z = 0.5;
    CHECK(orient3d(a, b, c, Vec3(0.25, 0.25, std::nextafter(z, 1.0))) != 0);
    CHECK(orient3d(a, b, c, Vec3(0.25, 0.25, std::nextafter(z, 1.0))) ==
          -orient3d(a, b, c, Vec3(0.25, 0.25, std::nextafter(z, 0.0))));
    // Far from the origin, where naive floating point loses every digit.
    const Vec3 o(1e15, 1e15, 1e15);
    CHECK(orient3d(o + a, o + b, o + c, o + Vec3(0.25, 0.25, 0.5)) == 0);
    // Collinear points along a long segment with coordinates that are exact in binary.
    CHECK(collinear(Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(0.5, 1, 1.5)));
    CHECK_FALSE(collinear(Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(0.5, 1, std::nextafter(1.5, 2.0))));
}

TEST_CASE("orient3d is antisymmetric under odd permutations on random inputs", "[geometry][predicates]") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 2000; ++i) {
        Vec3 p[4];
        for (auto& x : p) x = Vec3(u(rng), u(rng), u(rng));
        if (i % 3 == 0) p[3] = 0.5 * p[0] + 0.25 * p[1] + 0.25 * p[2];  // nearly coplanar (rounded)
        const int s = orient3d(p[0], p[1], p[2], p[3]);
        CHECK(orient3d(p[1], p[0], p[2], p[3]) == -s);
        CHECK(orient3d(p[1], p[2], p[0], p[3]) == s);
        CHECK(orient3d(p[0], p[1], p[3], p[2]) == -s);
    }
}

TEST_CASE("insphere is exact on cospherical points", "[geometry][predicates]") {
    // The unit sphere through a positively oriented tet of its points.
    const Vec3 a(1, 0, 0), b(0, 1, 0), c(-1, 0, 0), d(0, 0, 1);
    REQUIRE(orient3d(a, b, c, d) == 1);
    CHECK(insphere(a, b, c, d, Vec3(0, -1, 0)) == 0);  // on the sphere
    CHECK(insphere(a, b, c, d, Vec3(0, 0, -1)) == 0);
    CHECK(insphere(a, b, c, d, Vec3(0, 0, 0)) == 1);    // centre: inside
    CHECK(insphere(a, b, c, d, Vec3(0, 0, -1.5)) == -1);
    CHECK(insphere(a, b, c, d, Vec3(0, 0, std::nextafter(-1.0, -2.0))) == -1);
    CHECK(insphere(a, b, c, d, Vec3(0, 0, std::nextafter(-1.0, 0.0))) == 1);
}

TEST_CASE("coplanar_side tells sides of a line within a plane", "[geometry][predicates]") {
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    CHECK(coplanar_side(a, b, c, Vec3(0.5, 2, 0)) == 1);
    CHECK(coplanar_side(a, b, c, Vec3(0.5, -2, 0)) == -1);
    CHECK(coplanar_side(a, b, c, Vec3(0.5, 0, 0)) == 0);
}

#include <catch2/catch.hpp>

#include "ops/min_norm_point.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <random>
#include <vector>

using namespace remesh;

namespace {

// Independent exhaustive solver. In R^3 the nearest point of a polytope lies in
// the hull of at most 3 of its points, or is the origin inside the hull of 4
// (Carathéodory). For every subset of size <= 3, the minimum-norm point of its
// affine hull is found from the KKT system with a full-pivot LU; it is the
// answer if it lies in the subset's hull and satisfies the optimality
// certificate x·p_j >= |x|² for every input point.
Vec3 brute_force_min_norm(const std::vector<Vec3>& p) {
    const int n = static_cast<int>(p.size());
    double scale2 = 0;
    for (const auto& q : p) scale2 = std::max(scale2, q.squaredNorm());
    const double slack = 1e-9 * scale2;
    // Origin inside some tetrahedron of input points?
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            for (int c = b + 1; c < n; ++c)
                for (int d = c + 1; d < n; ++d) {
                    Eigen::Matrix4d m;
                    m << p[a].x(), p[b].x(), p[c].x(), p[d].x(), p[a].y(), p[b].y(), p[c].y(), p[d].y(), p[a].z(),
                        p[b].z(), p[c].z(), p[d].z(), 1, 1, 1, 1;
                    Eigen::FullPivLU<Eigen::Matrix4d> lu(m);
                    if (!lu.isInvertible()) continue;
                    const Eigen::Vector4d w = lu.solve(Eigen::Vector4d(0, 0, 0, 1));
                    if (w.minCoeff() >= -1e-12) return Vec3::Zero();
                }
    Vec3 best = Vec3::Zero();
    double best_norm = INFINITY;
    auto try_subset = [&](const std::vector<int>& s) {
        const int k = static_cast<int>(s.size());
        Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(k + 1, k + 1);
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(k + 1);
        for (int i = 0; i < k; ++i) {
            for (int j = 0; j < k; ++j) kkt(i, j) = p[s[i]].dot(p[s[j]]);
            kkt(i, k) = kkt(k, i) = 1;
        }
        rhs(k) = 1;
        Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
        if (!lu.isInvertible()) return;
        const Eigen::VectorXd w = lu.solve(rhs);
        Vec3 x = Vec3::Zero();
        for (int i = 0; i < k; ++i) {
            if (w(i) < -1e-12) return;
            x += w(i) * p[s[i]];
        }
        for (const auto& q : p)
            if (x.dot(q) < x.squaredNorm() - slack) return;
        if (x.norm() < best_norm) {
            best_norm = x.norm();
            best = x;
        }
    };
    for (int a = 0; a < n; ++a) {
        try_subset({a});
        for (int b = a + 1; b < n; ++b) {
            try_subset({a, b});
            for (int c = b + 1; c < n; ++c) try_subset({a, b, c});
        }
    }
    return best;
}

std::vector<Vec3> random_points(std::mt19937& rng, int n, const Vec3& centre, double spread) {
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<Vec3> p(n);
    for (auto& q : p) q = centre + spread * Vec3(g(rng), g(rng), g(rng));
    return p;
}

void check_against_brute_force(const std::vector<Vec3>& p) {
    std::vector<double> w(p.size());
    MinNormInfo info;
    const Vec3 x = min_norm_point(p.data(), static_cast<int>(p.size()), w.data(), &info);
    const Vec3 ref = brute_force_min_norm(p);
    double scale = 0;
    for (const auto& q : p) scale = std::max(scale, q.norm());
    INFO("n=" << p.size() << " x=" << x.transpose() << " ref=" << ref.transpose());
    CHECK((x - ref).norm() <= 1e-9 * scale);
    CHECK(info.contains_origin == (x.squaredNorm() == 0.0));
    // The weights are convex and reproduce x (unless snapped to zero).
    double sum = 0;
    Vec3 y = Vec3::Zero();
    for (size_t i = 0; i < p.size(); ++i) {
        CHECK(w[i] >= 0.0);
        sum += w[i];
        y += w[i] * p[i];
    }
    CHECK(sum == Approx(1.0).epsilon(1e-12));
    if (!info.contains_origin) CHECK((y - x).norm() <= 1e-12 * scale);
    // Optimality certificate.
    for (const auto& q : p) CHECK(x.dot(q) >= x.squaredNorm() - 1e-10 * scale * scale);
}

}  // namespace

TEST_CASE("min_norm_point matches an exhaustive solver on random sets", "[smoothing][min_norm_point]") {
    std::mt19937 rng(12345);
    int zero_cases = 0, nonzero_cases = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const int n = 1 + trial % 12;
        // Three families: around the origin (hull often contains it), shifted
        // (never), and grazing (origin near the hull boundary).
        const int family = (trial / 12) % 3;
        const Vec3 centre = family == 0 ? Vec3::Zero() : family == 1 ? Vec3(3, -1, 2) : Vec3(1.2, 0.3, -0.4);
        auto p = random_points(rng, n, centre, 1.0);
        check_against_brute_force(p);
        const Vec3 x = min_norm_point(p.data(), n);
        (x.squaredNorm() == 0 ? zero_cases : nonzero_cases)++;
    }
    CHECK(zero_cases > 50);
    CHECK(nonzero_cases > 300);
}

TEST_CASE("min_norm_point handles degenerate sets", "[smoothing][min_norm_point]") {
    SECTION("empty and single point") {
        CHECK(min_norm_point(nullptr, 0).squaredNorm() == 0.0);
        Vec3 p(1, 2, 3);
        CHECK(min_norm_point(&p, 1) == p);
    }
    SECTION("segment through the origin gives exactly zero") {
        std::vector<Vec3> p = {Vec3(1, 2, 3), Vec3(-2, -4, -6)};
        CHECK(min_norm_point(p.data(), 2).squaredNorm() == 0.0);
    }
    SECTION("segment not through the origin") {
        std::vector<Vec3> p = {Vec3(1, 1, 0), Vec3(1, -1, 0)};
        const Vec3 x = min_norm_point(p.data(), 2);
        CHECK((x - Vec3(1, 0, 0)).norm() < 1e-15);
    }
    SECTION("triangle containing the origin in its plane") {
        std::vector<Vec3> p = {Vec3(1, 0, 0), Vec3(-0.5, 0.8, 0), Vec3(-0.5, -0.8, 0)};
        CHECK(min_norm_point(p.data(), 3).squaredNorm() == 0.0);
    }
    SECTION("nearest point inside a face") {
        std::vector<Vec3> p = {Vec3(1, 0, 2), Vec3(-0.5, 0.8, 2), Vec3(-0.5, -0.8, 2), Vec3(0, 0, 5)};
        const Vec3 x = min_norm_point(p.data(), 4);
        CHECK((x - Vec3(0, 0, 2)).norm() < 1e-14);
    }
    SECTION("collinear, coplanar and repeated points") {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1, 1);
        for (int trial = 0; trial < 200; ++trial) {
            std::vector<Vec3> p;
            const Vec3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)), c(u(rng), u(rng), u(rng));
            const int kind = trial % 3;
            for (int i = 0; i < 8; ++i) {
                if (kind == 0) p.push_back(a + u(rng) * b);                   // collinear
                else if (kind == 1) p.push_back(a + u(rng) * b + u(rng) * c);  // coplanar
                else p.push_back(i % 2 ? a : b);                               // repeated
            }
            check_against_brute_force(p);
        }
    }
}

TEST_CASE("min_norm_point is no farther than any sampled hull point", "[smoothing][min_norm_point]") {
    std::mt19937 rng(99);
    std::exponential_distribution<double> ex(1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 5 + trial % 26;  // up to 30 points, as many as smoothing sees
        auto p = random_points(rng, n, Vec3(0.8, -0.5, 0.3) * (trial % 4), 1.0);
        const Vec3 x = min_norm_point(p.data(), n);
        double scale = 0;
        for (const auto& q : p) scale = std::max(scale, q.norm());
        double sampled = INFINITY;
        for (int s = 0; s < 20000; ++s) {
            // Uniform on the simplex of weights, sparsified to reach faces too.
            Vec3 y = Vec3::Zero();
            double sum = 0;
            const int keep = 1 + s % 4;
            for (int k = 0; k < keep; ++k) {
                const double w = ex(rng);
                y += w * p[rng() % n];
                sum += w;
            }
            sampled = std::min(sampled, (y / sum).norm());
        }
        CHECK(x.norm() <= sampled + 1e-12 * scale);
    }
}

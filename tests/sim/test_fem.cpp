// Material, element and integrator tests of elastic_sim: finite differences,
// patch test, inversion-free step bound, free fall, momentum, energy.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <elastic_sim/fem.hpp>
#include <elastic_sim/material.hpp>
#include <elastic_sim/simulation.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace elastic_sim;

namespace {

Mat3 random_F(std::mt19937& rng, double amplitude) {
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    Mat3 F;
    do {
        for (int i = 0; i < 9; ++i) F(i) = (i % 4 == 0 ? 1.0 : 0.0) + u(rng);
    } while (F.determinant() < 0.03);
    // Random rotation on top, so rotation variance is exercised.
    Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng) + 1.0);
    return q.normalized().toRotationMatrix() * F;
}

Material material(MaterialModel model) {
    Material m;
    m.model = model;
    m.youngs_modulus = 1e5;
    m.poisson_ratio = 0.4;
    return m;
}

SimulationOptions quiet_options() {
    SimulationOptions o;
    o.material = material(MaterialModel::stable_neo_hookean);
    o.gravity = Vec3::Zero();
    o.dt = 0.01;
    o.solver.linear_solver = LinearSolverKind::direct;
    return o;
}

}  // namespace

TEST_CASE("energy, stress and stress derivative match finite differences", "[sim]") {
    std::mt19937 rng(7);
    for (MaterialModel model : {MaterialModel::stable_neo_hookean, MaterialModel::corotational}) {
        const Material m = material(model);
        for (int trial = 0; trial < 20; ++trial) {
            const Mat3 F = random_F(rng, 0.3);
            const Mat3 P = first_piola(m, F);
            const Mat9 H = stress_derivative(m, F, false);
            const double h = 1e-6;
            Mat3 P_fd;
            Mat9 H_fd;
            for (int k = 0; k < 9; ++k) {
                Mat3 Fp = F, Fm = F;
                Fp(k) += h;
                Fm(k) -= h;
                P_fd(k) = (energy_density(m, Fp) - energy_density(m, Fm)) / (2 * h);
                const Mat3 dP = (first_piola(m, Fp) - first_piola(m, Fm)) / (2 * h);
                H_fd.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(dP.data());
            }
            CAPTURE(material_model_name(model), trial);
            CHECK((P - P_fd).norm() <= 1e-6 * P.norm() + 1e-3);
            CHECK((H - H_fd).norm() <= 1e-6 * H.norm());
            // Projection: PSD and unchanged where already PSD.
            const Mat9 Hp = stress_derivative(m, F, true);
            Eigen::SelfAdjointEigenSolver<Mat9> es(Hp);
            CHECK(es.eigenvalues().minCoeff() >= -1e-8 * H.norm());
        }
        // Rest state is stress free, and rotations cost nothing.
        CHECK(std::abs(energy_density(m, Mat3::Identity())) < 1e-9);
        CHECK(first_piola(m, Mat3::Identity()).norm() < 1e-9);
        const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
        CHECK(std::abs(energy_density(m, R)) < 1e-8);
    }
}

TEST_CASE("small-strain limit is linear elasticity", "[sim]") {
    for (MaterialModel model : {MaterialModel::stable_neo_hookean, MaterialModel::corotational}) {
        const Material m = material(model);
        const Mat9 H = stress_derivative(m, Mat3::Identity(), false);
        // Linear elasticity: C_ijkl = λ δij δkl + μ (δik δjl + δil δjk).
        const double mu = m.lame_mu(), la = m.lame_lambda();
        Mat9 C = Mat9::Zero();
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                for (int k = 0; k < 3; ++k)
                    for (int l = 0; l < 3; ++l)
                        C(i + 3 * j, k + 3 * l) = la * (i == j) * (k == l) + mu * ((i == k) * (j == l) + (i == l) * (j == k));
        // Equal on symmetric (strain) directions.
        for (int trial = 0; trial < 5; ++trial) {
            Mat3 E = Mat3::Random();
            E = 0.5 * (E + E.transpose());
            Eigen::Map<const Eigen::Matrix<double, 9, 1>> e(E.data());
            CHECK(std::abs(e.dot(H * e) - e.dot(C * e)) <= 1e-9 * e.dot(C * e));
        }
    }
}

TEST_CASE("element gradient and Hessian match finite differences", "[sim]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (MaterialModel model : {MaterialModel::stable_neo_hookean, MaterialModel::corotational}) {
        const Material m = material(model);
        const TetRest rest = make_tet_rest(Vec3(0, 0, 0), Vec3(1, 0.1, 0), Vec3(0.2, 0.9, 0.1), Vec3(0.1, 0.2, 1.1));
        for (int trial = 0; trial < 10; ++trial) {
            Vec12 x;
            x << 0, 0, 0, 1, 0.1, 0, 0.2, 0.9, 0.1, 0.1, 0.2, 1.1;
            for (int k = 0; k < 12; ++k) x(k) += u(rng);
            auto Ds_of = [](const Vec12& p) {
                return edge_matrix(p.segment<3>(0), p.segment<3>(3), p.segment<3>(6), p.segment<3>(9));
            };
            if (Ds_of(x).determinant() <= 0.1) continue;
            Vec12 g;
            Mat12 K;
            element_energy_gradient(m, rest, Ds_of(x), g, &K, false);
            Vec12 g_fd;
            Mat12 K_fd;
            const double h = 1e-6;
            for (int k = 0; k < 12; ++k) {
                Vec12 xp = x, xm = x, gp, gm;
                xp(k) += h;
                xm(k) -= h;
                g_fd(k) = (element_energy(m, rest, Ds_of(xp)) - element_energy(m, rest, Ds_of(xm))) / (2 * h);
                element_energy_gradient(m, rest, Ds_of(xp), gp, nullptr, false);
                element_energy_gradient(m, rest, Ds_of(xm), gm, nullptr, false);
                K_fd.col(k) = (gp - gm) / (2 * h);
            }
            CAPTURE(material_model_name(model), trial);
            CHECK((g - g_fd).norm() <= 1e-6 * g.norm() + 1e-4);
            CHECK((K - K_fd).norm() <= 1e-6 * K.norm());
            CHECK(std::abs(g.segment<3>(0).sum() + g.segment<3>(3).sum() + g.segment<3>(6).sum() + g.segment<3>(9).sum()) <=
                  1e-9 * g.norm());
        }
    }
}

TEST_CASE("patch test: affine deformation gives constant F and zero interior residual", "[sim]") {
    for (MaterialModel model : {MaterialModel::stable_neo_hookean, MaterialModel::corotational}) {
        SimulationOptions o = quiet_options();
        o.material = material(model);
        Simulation sim(remesh::test::kuhn_cube(4), o);
        Mat3 A;
        A << 1.2, 0.1, -0.05, 0.03, 0.9, 0.2, -0.1, 0.05, 1.1;
        const Vec3 b(0.3, -0.2, 0.5);
        SimState& s = sim.mutable_state();
        for (int i = 0; i < s.num_vertices(); ++i) s.x.segment<3>(3 * i) = A * s.x_initial.segment<3>(3 * i) + b;
        double max_dF = 0.0;
        for (int t = 0; t < s.num_tets(); ++t) max_dF = std::max(max_dF, (sim.deformation_gradient(t) - A).norm());
        CHECK(max_dF <= 1e-12);
        const Eigen::VectorXd f = sim.elastic_forces();
        double interior = 0.0, boundary = 0.0;
        for (int i = 0; i < s.num_vertices(); ++i) {
            const double fi = f.segment<3>(3 * i).norm();
            (s.contact_area(i) > 0.0 ? boundary : interior) = std::max(s.contact_area(i) > 0.0 ? boundary : interior, fi);
        }
        CAPTURE(material_model_name(model), interior, boundary);
        CHECK(boundary > 1.0);
        CHECK(interior <= 1e-10 * boundary);
    }
}

TEST_CASE("inversion-free step bound keeps every tet positive", "[sim]") {
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    int capped = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        Mat3 Ds = Mat3::Identity(), dD;
        for (int k = 0; k < 9; ++k) dD(k) = 2.0 * n(rng);
        const double a = inversion_free_step(Ds, dD, 1.0, 0.1);
        REQUIRE(a > 0.0);
        REQUIRE(a <= 1.0);
        for (int k = 1; k <= 50; ++k) {
            const double s = a * k / 50.0;
            REQUIRE((Ds + s * dD).determinant() >= 0.1 - 1e-9);
        }
        if (a < 1.0) {
            ++capped;
            CHECK((Ds + a * dD).determinant() == Approx(0.1).margin(1e-9));
        }
    }
    CHECK(capped > 100);
}

TEST_CASE("free fall follows 1/2 g t^2", "[sim]") {
    SimulationOptions o = quiet_options();
    o.gravity = Vec3(0, 0, -9.81);
    o.dt = 0.0025;
    Simulation sim(remesh::test::kuhn_cube(2), o);
    auto com = [&]() {
        Vec3 c = Vec3::Zero();
        const SimState& s = sim.state();
        for (int i = 0; i < s.num_vertices(); ++i) c += s.mass(i) * s.position(i);
        return Vec3(c / s.mass.sum());
    };
    const Vec3 c0 = com();
    for (int k = 0; k < 200; ++k) sim.step();
    const double t = sim.state().time;
    const double drop = c0.z() - com().z();
    CHECK(drop == Approx(0.5 * 9.81 * t * t).epsilon(0.01));
    CHECK(std::abs(com().x() - c0.x()) < 1e-12);
}

TEST_CASE("linear momentum is conserved in free flight", "[sim]") {
    SimulationOptions o = quiet_options();
    o.solver.newton_tolerance = 1e-10;
    Simulation sim(remesh::test::kuhn_cube(3), o);
    SimState& s = sim.mutable_state();
    // Spinning, translating and deforming.
    for (int i = 0; i < s.num_vertices(); ++i) {
        const Vec3 p = s.position(i) - Vec3(0.5, 0.5, 0.5);
        s.v.segment<3>(3 * i) = Vec3(0.3, -0.1, 0.2) + Vec3(0.5, 1.0, 2.0).cross(p) + 0.5 * Vec3(p.x(), 0, -p.z());
    }
    const Vec3 p0 = sim.momentum();
    double scale = 0.0;
    for (int i = 0; i < s.num_vertices(); ++i) scale += s.mass(i) * s.v.segment<3>(3 * i).norm();
    double drift = 0.0;
    for (int k = 0; k < 20; ++k) {
        const StepReport r = sim.step();
        REQUIRE(r.converged);
        drift = std::max(drift, (sim.momentum() - p0).norm());
    }
    CAPTURE(drift, scale);
    CHECK(drift <= 1e-10 * scale);
    CHECK(sim.min_J() > 0.0);
}

TEST_CASE("undamped backward Euler never increases the energy", "[sim]") {
    for (MaterialModel model : {MaterialModel::stable_neo_hookean, MaterialModel::corotational}) {
        SimulationOptions o = quiet_options();
        o.material = material(model);
        o.solver.newton_tolerance = 1e-10;
        Simulation sim(remesh::test::kuhn_cube(3), o);
        SimState& s = sim.mutable_state();
        for (int i = 0; i < s.num_vertices(); ++i) {
            const Vec3 X = s.x_initial.segment<3>(3 * i);
            s.x.segment<3>(3 * i) = Vec3(1.15 * X.x(), X.y() + 0.1 * X.z(), 0.9 * X.z());
        }
        double e_prev = sim.energies().total();
        const double e0 = e_prev;
        for (int k = 0; k < 40; ++k) {
            REQUIRE(sim.step().converged);
            const double e = sim.energies().total();
            CAPTURE(material_model_name(model), k, e, e_prev);
            CHECK(e <= e_prev + 1e-9 * e0);
            e_prev = e;
        }
        CHECK(e_prev < e0);
    }
}

TEST_CASE("Rayleigh damping dissipates energy", "[sim]") {
    auto run = [](double alpha, double beta) {
        SimulationOptions o = quiet_options();
        o.damping_mass = alpha;
        o.damping_stiffness = beta;
        o.solver.newton_tolerance = 1e-9;
        Simulation sim(remesh::test::kuhn_cube(3), o);
        SimState& s = sim.mutable_state();
        for (int i = 0; i < s.num_vertices(); ++i) s.x(3 * i) *= 1.15;
        for (int k = 0; k < 20; ++k) REQUIRE(sim.step().converged);
        REQUIRE(sim.min_J() > 0.0);
        return sim.energies().total();
    };
    const double none = run(0.0, 0.0), mass = run(2.0, 0.0), stiff = run(0.0, 0.01);
    CAPTURE(none, mass, stiff);
    CHECK(mass < 0.9 * none);
    CHECK(stiff < 0.9 * none);
}

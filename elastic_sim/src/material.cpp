/// @file material.cpp
/// @brief Stable Neo-Hookean and corotational energies, stresses and their
/// analytic Hessian eigensystems.
#include <elastic_sim/material.hpp>
#include "principal.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace elastic_sim {

const char* material_model_name(MaterialModel m) {
    return m == MaterialModel::corotational ? "corotational" : "stable_neo_hookean";
}

double Material::lame_mu() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
double Material::lame_lambda() const {
    return youngs_modulus * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
}
double Material::model_mu() const { return lame_mu(); }
double Material::model_lambda() const {
    return model == MaterialModel::stable_neo_hookean ? lame_lambda() + lame_mu() : lame_lambda();
}

void rotation_variant_svd(const Mat3& F, Mat3& U, Vec3& sigma, Mat3& V) {
    // V and σ² from the eigen-decomposition of FᵀF (closed form), then U from
    // the QR factorisation of F V (Gram-Schmidt); U and V are rotations and a
    // reflection shows as σ₂ < 0 (Irving et al. 2004 §5). Several times cheaper
    // than a Jacobi SVD and accurate enough for Hessians (stresses of the
    // stable Neo-Hookean model never use it).
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(F.transpose() * F);
    // Eigenvalues ascending: reorder to σ0 ≥ σ1 ≥ σ2.
    V.col(0) = es.eigenvectors().col(2);
    V.col(1) = es.eigenvectors().col(1);
    V.col(2) = V.col(0).cross(V.col(1));
    const Mat3 FV = F * V;
    Vec3 u0 = FV.col(0);
    const double n0 = u0.norm();
    if (!(n0 > 1e-300)) {  // F = 0
        U.setIdentity();
        V.setIdentity();
        sigma.setZero();
        return;
    }
    u0 /= n0;
    Vec3 u1 = FV.col(1) - u0.dot(FV.col(1)) * u0;
    double n1 = u1.norm();
    if (!(n1 > 1e-12 * n0)) {  // rank 1: any unit vector orthogonal to u0
        u1 = u0.unitOrthogonal();
        n1 = u1.dot(FV.col(1));
    } else {
        u1 /= n1;
    }
    U.col(0) = u0;
    U.col(1) = u1;
    U.col(2) = u0.cross(u1);
    sigma = Vec3(n0, n1, U.col(2).dot(FV.col(2)));
}

void barrier(const Material& m, double J, double& b, double& db, double& d2b) {
    b = db = d2b = 0.0;
    const double jh = m.barrier_J;
    if (!(jh > 0.0) || J >= jh) return;
    if (!(J > 0.0)) {
        b = std::numeric_limits<double>::infinity();
        return;
    }
    const double k = m.barrier_stiffness * m.model_mu();
    const double d = J - jh, l = std::log(J / jh);
    b = -k * d * d * l;
    db = -k * (2.0 * d * l + d * d / J);
    d2b = -k * (2.0 * l + 4.0 * d / J - d * d / (J * J));
}

namespace {

/// Pair (i, j) of twist/flip mode k: the two indices other than k.
inline int pair_i(int k) { return (k + 1) % 3; }
inline int pair_j(int k) { return (k + 2) % 3; }

void add_volumetric(const Vec3& s, double df, double d2f, PrincipalDerivatives& d);

/// Stable Neo-Hookean in principal stretches: Ψ(σ) = μ/2 Σσ² − 3μ/2 + λ/2 (σ0σ1σ2 − α)².
void snh_principal(double mu, double lambda, const Vec3& s, PrincipalDerivatives& d) {
    const double J = s(0) * s(1) * s(2);
    const double alpha = 1.0 + mu / lambda;
    const double r = lambda * (J - alpha);
    for (int i = 0; i < 3; ++i) d.gradient(i) = mu * s(i);
    d.hessian = mu * Mat3::Identity();
    add_volumetric(s, r, lambda, d);
    // Twist/flip of the μ/2 I_C part are μ (Smith et al. 2018 §4.3).
    d.twist.array() += mu;
    d.flip.array() += mu;
}

/// Adds a volumetric term f(J) with f'(J) = df, f''(J) = d2f, J = σ0σ1σ2:
/// ∂f/∂σ_i = f' σ_jσ_k, ∂²f/∂σ_i∂σ_j = f'' (σ_jσ_k)(σ_iσ_k) + f' σ_k (i ≠ j),
/// twist/flip eigenvalues ±f' σ_k (Smith et al. 2019 eqs. 7-8).
void add_volumetric(const Vec3& s, double df, double d2f, PrincipalDerivatives& d) {
    const Vec3 dJ(s(1) * s(2), s(2) * s(0), s(0) * s(1));
    d.gradient += df * dJ;
    d.hessian += d2f * dJ * dJ.transpose();
    for (int k = 0; k < 3; ++k) {
        const int i = pair_i(k), j = pair_j(k);
        d.hessian(i, j) += df * s(k);
        d.hessian(j, i) += df * s(k);
        d.twist(k) += df * s(k);
        d.flip(k) -= df * s(k);
    }
}

/// Corotational: Ψ(σ) = μ Σ(σ−1)² + λ/2 (Σσ − 3)².
void corot_principal(double mu, double lambda, const Vec3& s, PrincipalDerivatives& d) {
    const double tr = s.sum() - 3.0;
    for (int i = 0; i < 3; ++i) d.gradient(i) = 2.0 * mu * (s(i) - 1.0) + lambda * tr;
    d.hessian = Mat3::Constant(lambda);
    d.hessian.diagonal().array() += 2.0 * mu;
    for (int k = 0; k < 3; ++k) {
        const int i = pair_i(k), j = pair_j(k);
        const double sum = s(i) + s(j);
        // (Ψ_i + Ψ_j)/(σ_i + σ_j); σ_i + σ_j > 0 for a non-inverted tet.
        d.twist(k) = std::abs(sum) > 1e-300 ? (d.gradient(i) + d.gradient(j)) / sum : 2.0 * mu;
        d.flip(k) = 2.0 * mu;
    }
}

}  // namespace

PrincipalEigensystem principal_eigensystem(const Material& m, const Mat3& F) {
    PrincipalEigensystem e;
    rotation_variant_svd(F, e.U, e.sigma, e.V);
    PrincipalDerivatives d;
    if (m.model == MaterialModel::stable_neo_hookean)
        snh_principal(m.model_mu(), m.model_lambda(), e.sigma, d);
    else
        corot_principal(m.model_mu(), m.model_lambda(), e.sigma, d);
    double b, db, d2b;
    barrier(m, e.sigma.prod(), b, db, d2b);
    if (db != 0.0 || d2b != 0.0) add_volumetric(e.sigma, db, d2b, d);
    e.dpsi = d.gradient;
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(d.hessian);
    e.scale_values = es.eigenvalues();
    e.scale_vectors = es.eigenvectors();
    e.twist = d.twist;
    e.flip = d.flip;
    return e;
}

double energy_density(const Material& m, const Mat3& F) {
    const double mu = m.model_mu(), lambda = m.model_lambda();
    const double J = F.determinant();
    double b, db, d2b;
    barrier(m, J, b, db, d2b);
    if (m.model == MaterialModel::stable_neo_hookean) {
        const double alpha = 1.0 + mu / lambda;
        // Constant chosen so that Ψ(I) = 0.
        return 0.5 * mu * (F.squaredNorm() - 3.0) + 0.5 * lambda * ((J - alpha) * (J - alpha) - (mu / lambda) * (mu / lambda)) + b;
    }
    Mat3 U, V;
    Vec3 s;
    rotation_variant_svd(F, U, s, V);
    const double tr = s.sum() - 3.0;
    return mu * (s.array() - 1.0).square().sum() + 0.5 * lambda * tr * tr + b;
}

Mat3 first_piola(const Material& m, const Mat3& F) {
    const double mu = m.model_mu(), lambda = m.model_lambda();
    if (m.model == MaterialModel::stable_neo_hookean) {
        // P = μF + λ(J − α) ∂J/∂F, ∂J/∂F = [f1×f2, f2×f0, f0×f1] (Smith et al. 2018 eq. 19).
        Mat3 dJ;
        dJ.col(0) = F.col(1).cross(F.col(2));
        dJ.col(1) = F.col(2).cross(F.col(0));
        dJ.col(2) = F.col(0).cross(F.col(1));
        const double J = F.determinant();
        double b, db, d2b;
        barrier(m, J, b, db, d2b);
        return mu * F + (lambda * (J - 1.0 - mu / lambda) + db) * dJ;
    }
    Mat3 U, V;
    Vec3 s;
    rotation_variant_svd(F, U, s, V);
    const double tr = s.sum() - 3.0;
    double b, db, d2b;
    barrier(m, s.prod(), b, db, d2b);
    const Vec3 dJ(s(1) * s(2), s(2) * s(0), s(0) * s(1));
    Vec3 g;
    for (int i = 0; i < 3; ++i) g(i) = 2.0 * mu * (s(i) - 1.0) + lambda * tr + db * dJ(i);
    return U * g.asDiagonal() * V.transpose();
}

Mat9 stress_derivative(const Material& m, const Mat3& F, bool project) {
    const PrincipalEigensystem e = principal_eigensystem(m, F);
    Mat9 H = Mat9::Zero();
    for_each_mode(e, project, [&](double value, const Mat3& Q) {
        Eigen::Map<const Eigen::Matrix<double, 9, 1>> q(Q.data());
        H.noalias() += value * q * q.transpose();
    });
    return H;
}

}  // namespace elastic_sim

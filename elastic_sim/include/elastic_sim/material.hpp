#pragma once
/// @file material.hpp
/// @brief Isotropic hyperelastic materials for linear tets: stable Neo-Hookean
/// (Smith, de Goes, Kim 2018) and corotational linear (Müller & Gross 2004),
/// with the analytic eigensystem of the energy Hessian used for per-element
/// projection to PSD (Smith, de Goes, Kim 2019, "Analytic Eigensystems for
/// Isotropic Distortion Energies").

#include <Eigen/Core>

#include <string>

namespace elastic_sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using Vec12 = Eigen::Matrix<double, 12, 1>;

/// @brief The constitutive models.
enum class MaterialModel {
    stable_neo_hookean,  ///< Ψ = μ/2 (I_C − 3) + λ/2 (J − α)², α = 1 + μ/λ (Smith et al. 2018 eq. 13, log term dropped as in Kim & Eberle 2022)
    corotational,        ///< Ψ = μ ‖F − R‖² + λ/2 tr²(S − I), F = RS (Müller & Gross 2004; exact tangent)
};

/// @brief Name used in scene files: "stable_neo_hookean" or "corotational".
const char* material_model_name(MaterialModel m);

/// @brief Material parameters. The model constants μ, λ are derived from
/// Young's modulus and Poisson's ratio so that every model matches linear
/// elasticity at small strain.
struct Material {
    MaterialModel model = MaterialModel::stable_neo_hookean;
    double youngs_modulus = 1e5;  ///< E [Pa]
    double poisson_ratio = 0.4;   ///< ν in [0, 0.5)
    double density = 1000.0;      ///< ρ [kg/m³]
    /// Inversion barrier b(J) = −κ (J − Ĵ)² ln(J/Ĵ) for J < Ĵ (0 above; C², the
    /// IPC barrier of Li et al. 2020 eq. 6 applied to J), added to both
    /// models so that energy minimisation itself keeps tets away from J = 0
    /// (Smith et al.'s energy is finite there). Ĵ = barrier_J (0 disables).
    double barrier_J = 0.2;
    double barrier_stiffness = 1.0;  ///< κ / μ

    /// @brief Lamé μ = E / (2(1+ν)).
    double lame_mu() const;
    /// @brief Lamé λ = E ν / ((1+ν)(1−2ν)).
    double lame_lambda() const;
    /// @brief The μ of the model (Lamé μ for both models).
    double model_mu() const;
    /// @brief The λ of the model: Lamé λ for corotational, λ + μ for stable
    /// Neo-Hookean (Smith et al. 2018 §3.4, so that the linearisation is
    /// μ‖ε‖² + λ_Lamé/2 tr²ε).
    double model_lambda() const;
};

/// @brief The barrier b(J) and its first two derivatives (zero for J ≥ Ĵ,
/// +∞ energy for J ≤ 0).
void barrier(const Material& m, double J, double& b, double& db, double& d2b);

/// @brief Energy density Ψ(F) (per unit rest volume). Defined for every F
/// (also J ≤ 0), but the simulation never evaluates inverted tets.
double energy_density(const Material& m, const Mat3& F);

/// @brief First Piola-Kirchhoff stress P = ∂Ψ/∂F.
Mat3 first_piola(const Material& m, const Mat3& F);

/// @brief ∂²Ψ/∂F² as a 9×9 matrix in column-major vec(F) order, built from
/// the analytic eigensystem (3 scaling, 3 twist, 3 flip modes).
/// @param project clamp negative eigenvalues to 0 (projected Newton).
Mat9 stress_derivative(const Material& m, const Mat3& F, bool project);

/// @brief Rotation-variant SVD F = U diag(σ) Vᵀ with det U = det V = +1
/// (Irving, Teran, Fedkiw 2004): a negative determinant shows as σ₂ < 0.
void rotation_variant_svd(const Mat3& F, Mat3& U, Vec3& sigma, Mat3& V);

}  // namespace elastic_sim

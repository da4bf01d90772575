#pragma once
// Internal: the eigensystem of ∂²Ψ/∂F² for an isotropic energy written in
// principal stretches (Smith, de Goes, Kim 2019, TOG 38(1), §3-4).
#include <elastic_sim/material.hpp>

#include <cmath>

namespace elastic_sim {

/// Derivatives of Ψ(σ0, σ1, σ2) and the twist/flip eigenvalues; mode k of
/// twist/flip couples the two indices other than k.
struct PrincipalDerivatives {
    Vec3 gradient = Vec3::Zero();
    Mat3 hessian = Mat3::Zero();
    Vec3 twist = Vec3::Zero();
    Vec3 flip = Vec3::Zero();
};

/// F = U diag(σ) Vᵀ and the nine eigenpairs of ∂²Ψ/∂F²: scaling modes
/// U diag(e_m) Vᵀ (e_m eigenvectors of ∂²Ψ/∂σ²), twist and flip modes
/// U (e_i e_jᵀ ∓ e_j e_iᵀ)/√2 Vᵀ.
struct PrincipalEigensystem {
    Mat3 U, V;
    Vec3 sigma;
    Vec3 dpsi;            ///< ∂Ψ/∂σ
    Vec3 scale_values;    ///< eigenvalues of ∂²Ψ/∂σ²
    Mat3 scale_vectors;   ///< their eigenvectors (columns)
    Vec3 twist, flip;
};

PrincipalEigensystem principal_eigensystem(const Material& m, const Mat3& F);

/// Calls f(eigenvalue, Q) for the nine modes, Q the unit-norm 3×3 eigenvector
/// in the frame of F; eigenvalues clamped at 0 when project is set. Modes with
/// a zero (clamped) eigenvalue are skipped.
template <class Fn>
void for_each_mode(const PrincipalEigensystem& e, bool project, Fn&& f) {
    const double r = 1.0 / std::sqrt(2.0);
    auto emit = [&](double value, const Mat3& Esv) {
        if (project && value <= 0.0) return;
        f(value, Mat3(e.U * Esv * e.V.transpose()));
    };
    for (int m = 0; m < 3; ++m) emit(e.scale_values(m), Mat3(e.scale_vectors.col(m).asDiagonal()));
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        Mat3 T = Mat3::Zero(), L = Mat3::Zero();
        T(i, j) = -r;
        T(j, i) = r;
        L(i, j) = r;
        L(j, i) = r;
        emit(e.twist(k), T);
        emit(e.flip(k), L);
    }
}

}  // namespace elastic_sim

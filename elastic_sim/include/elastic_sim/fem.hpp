#pragma once
/// @file fem.hpp
/// @brief Linear-tet kinematics: rest shape, deformation gradient, element
/// energy, forces and (projected) stiffness (field notes §3; Sifakis & Barbič
/// 2012, "FEM simulation of 3D deformable solids", §4).

#include <elastic_sim/material.hpp>

namespace elastic_sim {

/// @brief Rest shape of one tet: inverse rest edge matrix and rest volume.
/// Dm = [X1−X0, X2−X0, X3−X0] for the tet's vertex order; F = Ds Dm⁻¹.
struct TetRest {
    Mat3 Dm_inv = Mat3::Identity();
    double volume = 0.0;  ///< rest volume det(Dm)/6 > 0
};

/// @brief Edge matrix [p1−p0, p2−p0, p3−p0].
inline Mat3 edge_matrix(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
    Mat3 D;
    D.col(0) = p1 - p0;
    D.col(1) = p2 - p0;
    D.col(2) = p3 - p0;
    return D;
}

/// @brief Rest shape of a tet from its rest positions.
/// @throws std::invalid_argument if the tet is degenerate or negatively oriented.
TetRest make_tet_rest(const Vec3& X0, const Vec3& X1, const Vec3& X2, const Vec3& X3);

/// @brief Element energy V Ψ(F), its gradient with respect to the 12 vertex
/// coordinates (vertex-major: x0,y0,z0,x1,...) and optionally its Hessian.
/// @param hessian if non-null, receives V Gᵀ ∂²Ψ/∂F² G (12×12).
/// @param project project ∂²Ψ/∂F² to PSD (so the 12×12 block is PSD).
double element_energy_gradient(const Material& m, const TetRest& rest, const Mat3& Ds, Vec12& gradient,
                               Mat12* hessian, bool project);

/// @brief Element energy only: V Ψ(Ds Dm⁻¹).
double element_energy(const Material& m, const TetRest& rest, const Mat3& Ds);

/// @brief Largest α in (0, alpha_max] such that det(Ds + α dDs) ≥ eta·det(Ds)
/// for all α' ≤ α, i.e. the tet shrinks by at most the factor eta and never
/// inverts along the segment (the cubic of the field notes §3, solved by
/// monotone bracketing). Requires det(Ds) > 0.
double inversion_free_step(const Mat3& Ds, const Mat3& dDs, double alpha_max, double eta = 0.1);

}  // namespace elastic_sim

/// @file fem.cpp
/// @brief Element kinematics, energy, forces, stiffness and the
/// inversion-free step bound.
#include <elastic_sim/fem.hpp>
#include "principal.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace elastic_sim {

TetRest make_tet_rest(const Vec3& X0, const Vec3& X1, const Vec3& X2, const Vec3& X3) {
    const Mat3 Dm = edge_matrix(X0, X1, X2, X3);
    const double det = Dm.determinant();
    if (!(det > 0.0)) throw std::invalid_argument("degenerate or negatively oriented rest tet");
    TetRest r;
    r.Dm_inv = Dm.inverse();
    r.volume = det / 6.0;
    return r;
}

namespace {

/// Gᵀ (3×4): column k is ∂N_k/∂X, so that ∂F/∂x_k = (·) ⊗ G_k and the force
/// on vertex k is −V P G_k (Sifakis & Barbič 2012 §4.3).
Eigen::Matrix<double, 3, 4> shape_gradients(const Mat3& Dm_inv) {
    Eigen::Matrix<double, 3, 4> G;
    G.rightCols<3>() = Dm_inv.transpose();
    G.col(0) = -G.rightCols<3>().rowwise().sum();
    return G;
}

}  // namespace

double element_energy(const Material& m, const TetRest& rest, const Mat3& Ds) {
    return rest.volume * energy_density(m, Ds * rest.Dm_inv);
}

double element_energy_gradient(const Material& m, const TetRest& rest, const Mat3& Ds, Vec12& gradient,
                               Mat12* hessian, bool project) {
    const Mat3 F = Ds * rest.Dm_inv;
    const Eigen::Matrix<double, 3, 4> G = shape_gradients(rest.Dm_inv);
    const double V = rest.volume;
    if (!hessian) {
        const Eigen::Matrix<double, 3, 4> f = V * first_piola(m, F) * G;
        gradient = Eigen::Map<const Vec12>(f.data());
        return V * energy_density(m, F);
    }
    const PrincipalEigensystem e = principal_eigensystem(m, F);
    // P = U diag(∂Ψ/∂σ) Vᵀ for every isotropic energy; the stable Neo-Hookean
    // stress has a closed form that does not depend on the decomposition.
    const Mat3 P = m.model == MaterialModel::stable_neo_hookean ? first_piola(m, F)
                                                                 : Mat3(e.U * e.dpsi.asDiagonal() * e.V.transpose());
    const Eigen::Matrix<double, 3, 4> f = V * P * G;
    gradient = Eigen::Map<const Vec12>(f.data());
    // K = V Σ_m λ_m w_m w_mᵀ with w_m = vec(U E_m Vᵀ G) (Smith et al. 2019 §4):
    // collect the nine w_m as the columns of W and form W Λ Wᵀ in one product.
    const Eigen::Matrix<double, 3, 4> M = e.V.transpose() * G;
    Eigen::Matrix<double, 12, 9> W;
    Eigen::Matrix<double, 9, 1> lam;
    int cols = 0;
    auto push = [&](double value, const Eigen::Matrix<double, 3, 4>& EM) {
        const Eigen::Matrix<double, 3, 4> w = e.U * EM;
        W.col(cols) = Eigen::Map<const Vec12>(w.data());
        lam(cols++) = project && value < 0.0 ? 0.0 : V * value;
    };
    for (int k = 0; k < 3; ++k) push(e.scale_values(k), e.scale_vectors.col(k).asDiagonal() * M);
    const double r = 1.0 / std::sqrt(2.0);
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        Eigen::Matrix<double, 3, 4> T = Eigen::Matrix<double, 3, 4>::Zero(), L = T;
        // Twist (e_i e_jᵀ − e_j e_iᵀ)/√2, flip (e_i e_jᵀ + e_j e_iᵀ)/√2, times M.
        T.row(i) = -r * M.row(j);
        T.row(j) = r * M.row(i);
        L.row(i) = r * M.row(j);
        L.row(j) = r * M.row(i);
        push(e.twist(k), T);
        push(e.flip(k), L);
    }
    const Eigen::Matrix<double, 12, 9> WL = W * lam.asDiagonal();
    hessian->noalias() = WL.lazyProduct(W.transpose());
    return V * energy_density(m, F);
}

namespace {

/// Adjugate (transposed cofactor matrix), defined for singular matrices too.
Mat3 adjugate(const Mat3& A) {
    Mat3 cof;
    cof.col(0) = A.col(1).cross(A.col(2));
    cof.col(1) = A.col(2).cross(A.col(0));
    cof.col(2) = A.col(0).cross(A.col(1));
    return cof.transpose();
}

/// p(α) = a0 + a1 α + a2 α² + a3 α³.
inline double cubic(const double a[4], double t) { return a[0] + t * (a[1] + t * (a[2] + t * a[3])); }

/// First root of p in [lo, hi] given p(lo) > 0 ≥ p(hi) and p monotone there.
double bisect(const double a[4], double lo, double hi) {
    for (int it = 0; it < 80 && hi - lo > 1e-14 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (cubic(a, mid) > 0.0 ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace

double inversion_free_step(const Mat3& Ds, const Mat3& dDs, double alpha_max, double eta) {
    // det(A + αB) = det A + α tr(adj(A) B) + α² tr(adj(B) A) + α³ det B.
    const double d0 = Ds.determinant();
    double a[4] = {(1.0 - eta) * d0, (adjugate(Ds) * dDs).trace(), (adjugate(dDs) * Ds).trace(), dDs.determinant()};
    const double scale = 1.0 / d0;
    for (double& c : a) c *= scale;
    // Split [0, alpha_max] at the critical points of p (roots of p').
    double cuts[4] = {0.0, alpha_max, alpha_max, alpha_max};
    int n = 1;
    const double qa = 3.0 * a[3], qb = 2.0 * a[2], qc = a[1];
    if (std::abs(qa) > 1e-300) {
        const double disc = qb * qb - 4.0 * qa * qc;
        if (disc >= 0.0) {
            const double sq = std::sqrt(disc);
            const double q = -0.5 * (qb + (qb >= 0.0 ? sq : -sq));
            double r1 = q / qa, r2 = q != 0.0 ? qc / q : r1;
            if (r1 > r2) std::swap(r1, r2);
            if (r1 > 0.0 && r1 < alpha_max) cuts[n++] = r1;
            if (r2 > 0.0 && r2 < alpha_max && r2 != r1) cuts[n++] = r2;
        }
    } else if (std::abs(qb) > 1e-300) {
        const double r = -qc / qb;
        if (r > 0.0 && r < alpha_max) cuts[n++] = r;
    }
    cuts[n++] = alpha_max;
    for (int i = 0; i + 1 < n; ++i)
        if (cubic(a, cuts[i + 1]) <= 0.0) return bisect(a, cuts[i], cuts[i + 1]);
    return alpha_max;
}

}  // namespace elastic_sim

#pragma once
// Internal: the sparse Hessian with a fixed 3×3-block pattern built once per
// topology, direct scatter of element blocks into the value array, Dirichlet
// masking and the two linear solvers.
#include <elastic_sim/simulation.hpp>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace elastic_sim {

using SparseMatrix = Eigen::SparseMatrix<double>;

class LinearSystem {
public:
    /// Builds the pattern (every vertex pair sharing a tet) and the scatter
    /// offsets; the next solve redoes the symbolic analysis.
    void build(int num_vertices, const std::vector<remesh::TetVertices>& tets);

    /// Sets every value to zero.
    void set_zero() { std::fill(m_H.valuePtr(), m_H.valuePtr() + m_H.nonZeros(), 0.0); }
    /// H += K for the element block of tet t.
    void add_element(int t, const Mat12& K);
    /// H_ii += s·I for vertex i.
    void add_diagonal(int i, double s);
    /// H_ii += K for vertex i.
    void add_vertex_block(int i, const Mat3& K);

    /// The matrix (full symmetric storage, column-major).
    SparseMatrix& matrix() { return m_H; }
    const SparseMatrix& matrix() const { return m_H; }

    /// Replaces rows and columns of fixed DOFs by the identity.
    void mask(const std::vector<std::uint8_t>& fixed_dof);

    /// Solves H x = b. Returns false if the factorisation or CG failed.
    /// @param iterations receives the CG iteration count (0 when direct).
    bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, const SolverOptions& opt, int& iterations);

private:
    SparseMatrix m_H;
    std::vector<std::array<int, 16>> m_block;      // per tet: offset of entry (3 v_a, 3 v_b), index a + 4b
    std::vector<std::array<int, 4>> m_tet_stride;  // per tet: column length of each vertex's block column
    std::vector<int> m_diag;                   // per vertex: offset of entry (3i, 3i)
    bool m_analyzed = false;
    Eigen::SimplicialLDLT<SparseMatrix> m_ldlt;
};

}  // namespace elastic_sim

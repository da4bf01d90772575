/// @file linear_system.cpp
/// @brief Sparse Hessian assembly and linear solves for Newton.
#include "linear_system.hpp"

#include <Eigen/IterativeLinearSolvers>

#include <algorithm>

namespace elastic_sim {

namespace {

/// Block-Jacobi preconditioner with 3×3 vertex blocks, in the interface Eigen's
/// ConjugateGradient expects.
class BlockJacobi {
public:
    using StorageIndex = int;
    enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic };
    BlockJacobi() = default;
    template <class M>
    explicit BlockJacobi(const M& A) { compute(A); }
    template <class M>
    BlockJacobi& analyzePattern(const M&) { return *this; }
    template <class M>
    BlockJacobi& factorize(const M& A) { return compute(A); }
    template <class M>
    BlockJacobi& compute(const M& A) {
        const int n = static_cast<int>(A.cols()) / 3;
        m_inv.assign(n, Mat3::Zero());
        for (int c = 0; c < A.outerSize(); ++c)
            for (typename M::InnerIterator it(A, c); it; ++it)
                if (it.row() / 3 == c / 3) m_inv[c / 3](it.row() % 3, c % 3) = it.value();
        for (Mat3& B : m_inv) {
            Eigen::LLT<Mat3> llt(B);
            B = llt.info() == Eigen::Success ? Mat3(llt.solve(Mat3::Identity())) : Mat3(B.diagonal().cwiseInverse().asDiagonal());
        }
        return *this;
    }
    Eigen::Index rows() const { return 3 * static_cast<Eigen::Index>(m_inv.size()); }
    Eigen::Index cols() const { return rows(); }
    template <class Rhs, class Dest>
    void _solve_impl(const Rhs& b, Dest& x) const {
        for (std::size_t i = 0; i < m_inv.size(); ++i) x.template segment<3>(3 * i) = m_inv[i] * b.template segment<3>(3 * i);
    }
    template <class Rhs>
    Eigen::Solve<BlockJacobi, Rhs> solve(const Eigen::MatrixBase<Rhs>& b) const { return {*this, b.derived()}; }
    Eigen::ComputationInfo info() const { return Eigen::Success; }

private:
    std::vector<Mat3> m_inv;
};

}  // namespace

void LinearSystem::build(int num_vertices, const std::vector<remesh::TetVertices>& tets) {
    std::vector<std::vector<int>> nbrs(num_vertices);
    for (int i = 0; i < num_vertices; ++i) nbrs[i].push_back(i);
    for (const auto& t : tets)
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b)
                if (a != b) nbrs[t[b]].push_back(t[a]);
    for (auto& n : nbrs) {
        std::sort(n.begin(), n.end());
        n.erase(std::unique(n.begin(), n.end()), n.end());
    }
    const int N = 3 * num_vertices;
    std::vector<Eigen::Triplet<double>> trip;
    std::size_t nnz = 0;
    for (const auto& n : nbrs) nnz += 9 * n.size();
    trip.reserve(nnz);
    for (int j = 0; j < num_vertices; ++j)
        for (int i : nbrs[j])
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) trip.emplace_back(3 * i + r, 3 * j + c, 0.0);
    m_H.resize(N, N);
    m_H.setFromTriplets(trip.begin(), trip.end());
    m_H.makeCompressed();
    const int* outer = m_H.outerIndexPtr();
    const int* inner = m_H.innerIndexPtr();
    auto offset = [&](int row, int col) {
        return static_cast<int>(std::lower_bound(inner + outer[col], inner + outer[col + 1], row) - inner);
    };
    m_diag.resize(num_vertices);
    for (int i = 0; i < num_vertices; ++i) m_diag[i] = offset(3 * i, 3 * i);
    m_block.resize(tets.size());
    m_tet_stride.resize(tets.size());
    for (std::size_t t = 0; t < tets.size(); ++t)
        for (int b = 0; b < 4; ++b) {
            const int vb = tets[t][b];
            m_tet_stride[t][b] = outer[3 * vb + 1] - outer[3 * vb];
            for (int a = 0; a < 4; ++a) m_block[t][a + 4 * b] = offset(3 * tets[t][a], 3 * vb);
        }
    m_analyzed = false;
}

void LinearSystem::add_element(int t, const Mat12& K) {
    double* val = m_H.valuePtr();
    const auto& blk = m_block[t];
    for (int b = 0; b < 4; ++b) {
        const int stride = m_tet_stride[t][b];  // all columns of a vertex have the same rows
        for (int a = 0; a < 4; ++a) {
            const int base = blk[a + 4 * b];
            for (int c = 0; c < 3; ++c)
                for (int r = 0; r < 3; ++r) val[base + c * stride + r] += K(3 * a + r, 3 * b + c);
        }
    }
}

void LinearSystem::add_diagonal(int i, double s) {
    double* val = m_H.valuePtr();
    const int base = m_diag[i];
    const int stride = m_H.outerIndexPtr()[3 * i + 1] - m_H.outerIndexPtr()[3 * i];
    for (int c = 0; c < 3; ++c) val[base + c * stride + c] += s;
}

void LinearSystem::add_vertex_block(int i, const Mat3& K) {
    double* val = m_H.valuePtr();
    const int base = m_diag[i];
    const int stride = m_H.outerIndexPtr()[3 * i + 1] - m_H.outerIndexPtr()[3 * i];
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) val[base + c * stride + r] += K(r, c);
}

void LinearSystem::mask(const std::vector<std::uint8_t>& fixed_dof) {
    double* val = m_H.valuePtr();
    const int* outer = m_H.outerIndexPtr();
    const int* inner = m_H.innerIndexPtr();
    for (int c = 0; c < m_H.outerSize(); ++c)
        for (int k = outer[c]; k < outer[c + 1]; ++k) {
            const int r = inner[k];
            if (fixed_dof[c] || fixed_dof[r]) val[k] = r == c ? 1.0 : 0.0;
        }
}

bool LinearSystem::solve(const Eigen::VectorXd& b, Eigen::VectorXd& x, const SolverOptions& opt, int& iterations) {
    iterations = 0;
    const bool direct = opt.linear_solver == LinearSolverKind::direct ||
                        (opt.linear_solver == LinearSolverKind::automatic && m_H.rows() <= opt.direct_max_dofs);
    if (direct) {
        if (!m_analyzed) {
            // Symbolic analysis once per topology (redone after a remesh).
            m_ldlt.analyzePattern(m_H);
            m_analyzed = true;
        }
        m_ldlt.factorize(m_H);
        if (m_ldlt.info() != Eigen::Success) return false;
        x = m_ldlt.solve(b);
        return m_ldlt.info() == Eigen::Success && x.allFinite();
    }
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, BlockJacobi> cg;
    cg.setTolerance(opt.cg_tolerance);
    cg.setMaxIterations(opt.cg_max_iterations);
    cg.compute(m_H);
    x = cg.solve(b);
    iterations = static_cast<int>(cg.iterations());
    return x.allFinite();
}

}  // namespace elastic_sim

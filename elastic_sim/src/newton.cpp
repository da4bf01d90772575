/// @file newton.cpp
/// @brief One backward Euler step as the minimisation of the incremental
/// potential (field notes §3; Martin et al. 2011 "Example-based elastic
/// materials"; Li et al. 2020 "IPC" §3):
///   E(x) = Σ m_i/(2h²)‖x_i − x̂_i‖² + α/(2h) Σ m_i‖x_i − x_n,i‖²
///        + β/(2h) (x − x_n)ᵀ K(x_n) (x − x_n) + Σ_e V_e Ψ(F_e) + E_contact(x),
/// x̂ = x_n + h v_n + h² g, solved by projected Newton with a backtracking
/// line search whose step is capped so that no tet inverts.
#include <elastic_sim/simulation.hpp>
#include "linear_system.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace elastic_sim {

namespace {

double now_seconds() {
    using clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

struct ActivePlane {
    Vec3 n, p;
    double k;
};

/// The incremental potential of one step and its derivatives.
class IncrementalPotential {
public:
    IncrementalPotential(const SimState& s, const SimulationOptions& o, double h) : s(s), o(o), h(h) {}

    const SimState& s;
    const SimulationOptions& o;
    double h;
    Eigen::VectorXd xn, xhat;
    std::vector<ActivePlane> planes;
    const SparseMatrix* Kn = nullptr;  // Rayleigh stiffness matrix at x_n (β > 0)

    Mat3 Ds(const Eigen::VectorXd& x, int t) const {
        const auto& v = s.tets[t];
        return edge_matrix(x.segment<3>(3 * v[0]), x.segment<3>(3 * v[1]), x.segment<3>(3 * v[2]), x.segment<3>(3 * v[3]));
    }

    /// E(x), or +∞ if some tet is inverted or degenerate (J ≤ 0).
    double energy(const Eigen::VectorXd& x) const {
        double e = 0.0;
        for (int t = 0; t < s.num_tets(); ++t) {
            const Mat3 D = Ds(x, t);
            if (!(D.determinant() > o.solver.min_J * 6.0 * s.rest[t].volume)) return std::numeric_limits<double>::infinity();
            e += element_energy(o.material, s.rest[t], D);
        }
        const double a = 0.5 / (h * h), b = 0.5 * o.damping_mass / h;
        for (int i = 0; i < s.num_vertices(); ++i) {
            e += s.mass(i) * (a * (x.segment<3>(3 * i) - xhat.segment<3>(3 * i)).squaredNorm() +
                              b * (x.segment<3>(3 * i) - xn.segment<3>(3 * i)).squaredNorm());
        }
        if (Kn) {
            const Eigen::VectorXd dx = x - xn;
            e += 0.5 * o.damping_stiffness / h * dx.dot(*Kn * dx);
        }
        return e + contact_energy(x, nullptr, nullptr);
    }

    /// Penalty energy; adds its gradient and Hessian when given.
    double contact_energy(const Eigen::VectorXd& x, Eigen::VectorXd* g, LinearSystem* H) const {
        double e = 0.0;
        for (const ActivePlane& p : planes)
            for (int i = 0; i < s.num_vertices(); ++i) {
                const double A = s.contact_area(i);
                if (A == 0.0) continue;
                const double depth = p.n.dot(p.p - x.segment<3>(3 * i));
                if (depth <= 0.0) continue;
                e += 0.5 * p.k * A * depth * depth;
                if (g) g->segment<3>(3 * i) -= p.k * A * depth * p.n;
                if (H) H->add_vertex_block(i, p.k * A * p.n * p.n.transpose());
            }
        return e;
    }

    /// Elastic energy; adds its gradient and (projected) Hessian to g and H.
    double assemble_elastic(const Eigen::VectorXd& x, Eigen::VectorXd& g, LinearSystem& H) const {
        Vec12 ge;
        Mat12 Ke;
        double e = 0.0;
        for (int t = 0; t < s.num_tets(); ++t) {
            e += element_energy_gradient(o.material, s.rest[t], Ds(x, t), ge, &Ke, o.solver.project_hessian);
            const auto& v = s.tets[t];
            for (int k = 0; k < 4; ++k) g.segment<3>(3 * v[k]) += ge.segment<3>(3 * k);
            H.add_element(t, Ke);
        }
        return e;
    }

    /// E(x); sets g = ∇E and H = ∇²E (projected) at x.
    double assemble(const Eigen::VectorXd& x, Eigen::VectorXd& g, LinearSystem& H) const {
        g.setZero(x.size());
        H.set_zero();
        double e = assemble_elastic(x, g, H);
        const double a = 1.0 / (h * h), b = o.damping_mass / h;
        for (int i = 0; i < s.num_vertices(); ++i) {
            const Vec3 dh = x.segment<3>(3 * i) - xhat.segment<3>(3 * i), dn = x.segment<3>(3 * i) - xn.segment<3>(3 * i);
            e += 0.5 * s.mass(i) * (a * dh.squaredNorm() + b * dn.squaredNorm());
            g.segment<3>(3 * i) += s.mass(i) * (a * dh + b * dn);
            H.add_diagonal(i, s.mass(i) * (a + b));
        }
        if (Kn) {
            const double c = o.damping_stiffness / h;
            const Eigen::VectorXd kdx = *Kn * (x - xn);
            e += 0.5 * c * (x - xn).dot(kdx);
            g += c * kdx;
            double* val = H.matrix().valuePtr();
            const double* kv = Kn->valuePtr();
            for (Eigen::Index k = 0; k < Kn->nonZeros(); ++k) val[k] += c * kv[k];
        }
        return e + contact_energy(x, &g, &H);
    }

    /// Largest α ≤ 1 along d keeping every tet's J above max_shrink × its
    /// current J and above min_J.
    double max_step(const Eigen::VectorXd& x, const Eigen::VectorXd& d) const {
        double alpha = 1.0;
        for (int t = 0; t < s.num_tets(); ++t) {
            const Mat3 dD = Ds(d, t);
            if (dD.cwiseAbs().maxCoeff() == 0.0) continue;
            const Mat3 D = Ds(x, t);
            const double J = D.determinant() / (6.0 * s.rest[t].volume);
            const double eta = std::min(1.0, std::max(o.solver.max_shrink, o.solver.min_J / J));
            alpha = std::min(alpha, inversion_free_step(D, dD, alpha, eta));
        }
        return alpha;
    }
};

}  // namespace

Simulation::StepResult Simulation::solve_step(double t0, double h) {
    SimState& s = m_state;
    const SolverOptions& so = m_options.solver;
    const int n = s.num_vertices();
    const double t1 = t0 + h;
    IncrementalPotential ip(s, m_options, h);
    ip.xn = s.x;
    ip.xhat = s.x + h * s.v;
    for (int i = 0; i < n; ++i) ip.xhat.segment<3>(3 * i) += h * h * m_options.gravity;
    for (const Plane& p : m_options.planes)
        if (p.active(t1)) ip.planes.push_back({p.normal, p.point.at(t1), p.stiffness > 0.0 ? p.stiffness : m_auto_stiffness});

    // Dirichlet DOFs: prescribed vertices at t1 and massless (isolated) vertices.
    std::vector<std::uint8_t> fixed(3 * n, 0);
    Eigen::VectorXd target = s.x;
    for (std::size_t g = 0; g < m_options.prescribed.size(); ++g) {
        const PrescribedGroup& grp = m_options.prescribed[g];
        if (t1 > grp.release_time + 1e-9 * m_options.dt) continue;
        for (std::size_t k = 0; k < grp.vertices.size(); ++k) {
            const int i = grp.vertices[k];
            target.segment<3>(3 * i) = grp.motion.position(s.anchors[g][k], t1);
            fixed[3 * i] = fixed[3 * i + 1] = fixed[3 * i + 2] = 1;
        }
    }
    for (int i = 0; i < n; ++i)
        if (s.mass(i) == 0.0) fixed[3 * i] = fixed[3 * i + 1] = fixed[3 * i + 2] = 1;

    // Rayleigh stiffness damping uses the projected elastic Hessian at x_n.
    SparseMatrix Kn;
    if (m_options.damping_stiffness > 0.0) {
        Eigen::VectorXd dummy = Eigen::VectorXd::Zero(3 * n);
        m_system->set_zero();
        ip.assemble_elastic(s.x, dummy, *m_system);
        Kn = m_system->matrix();
        ip.Kn = &Kn;
    }

    // Initial guess: free DOFs toward x̂ as far as no tet shrinks too much.
    Eigen::VectorXd x = s.x;
    {
        Eigen::VectorXd d = ip.xhat - s.x;
        for (int k = 0; k < 3 * n; ++k)
            if (fixed[k]) d(k) = 0.0;
        x += ip.max_step(x, d) * d;
    }
    bool bc_pending = false;
    for (int k = 0; k < 3 * n; ++k)
        if (fixed[k] && x(k) != target(k)) bc_pending = true;

    StepResult res;
    // An inexact (CG) direction can make a nearly flat tet block the step;
    // then the rest of the step uses the exact direct solve.
    // If even the exact projected-Newton direction is blocked (clamped
    // negative curvature around a nearly flat tet), fall back to the
    // mass-preconditioned gradient, a descent direction on which the barrier
    // keeps every tet positive.
    SolverOptions lso = so;
    bool gradient_mode = false;
    auto fall_back_to_direct = [&lso, &gradient_mode]() {
        if (lso.linear_solver != LinearSolverKind::direct) {
            lso.linear_solver = LinearSolverKind::direct;
            return true;
        }
        if (gradient_mode) return false;
        gradient_mode = true;
        return true;
    };
    Eigen::VectorXd g, d, rhs, db(3 * n);
    const double tol = so.newton_tolerance * m_length * h;
    for (int it = 0; it < so.max_newton_iterations; ++it) {
        ++res.iterations;
        const double e0 = ip.assemble(x, g, *m_system);
        db.setZero();
        for (int k = 0; k < 3 * n; ++k)
            if (fixed[k]) db(k) = target(k) - x(k);
        rhs = -g;
        if (bc_pending) rhs -= m_system->matrix() * db;
        for (int k = 0; k < 3 * n; ++k)
            if (fixed[k]) rhs(k) = db(k);
        m_system->mask(fixed);
        int lin_it = 0;
        if (gradient_mode && !bc_pending) {
            d.resize(3 * n);
            for (int k = 0; k < 3 * n; ++k)
                d(k) = fixed[k] ? 0.0 : -g(k) / (s.mass(k / 3) * (1.0 / (h * h) + m_options.damping_mass / h));
        } else if (!m_system->solve(rhs, d, lso, lin_it)) {
            if (fall_back_to_direct()) continue;
            break;
        }
        res.linear_iterations += lin_it;
        for (int k = 0; k < 3 * n; ++k)
            if (fixed[k]) d(k) = db(k);
        const double alpha_max = ip.max_step(x, d);
        if (alpha_max < 1e-6 && fall_back_to_direct()) continue;
        if (bc_pending) {
            // Moving prescribed vertices: no descent test (the constraint
            // moves), only the inversion-free cap.
            if (alpha_max >= 1.0) {
                x += d;
                for (int k = 0; k < 3 * n; ++k)
                    if (fixed[k]) x(k) = target(k);
                bc_pending = false;
            } else {
                x += alpha_max * d;
            }
            continue;
        }
        const double slope = g.dot(d);
        const double dnorm = d.lpNorm<Eigen::Infinity>();
        if (dnorm <= tol || !(slope < 0.0)) {
            // Converged (IPC-style ‖Δx‖∞/h test), or not a descent direction,
            // which happens only at the solution up to round-off.
            if (gradient_mode) {  // a small gradient step says nothing about convergence
                gradient_mode = false;
                continue;
            }
            if (alpha_max >= 1.0) x += d;
            res.converged = dnorm <= 10.0 * tol;
            break;
        }
        double alpha = alpha_max;
        bool accepted = false;
        Eigen::VectorXd xt;
        for (int ls = 0; ls < 50; ++ls, alpha *= 0.5) {
            xt = x + alpha * d;
            ++res.energy_evaluations;
            const double e1 = ip.energy(xt);
            if (e1 <= e0 + so.armijo * alpha * slope + 1e-14 * std::abs(e0)) {
                accepted = true;
                break;
            }
        }
        if (!accepted) {
            if (fall_back_to_direct()) continue;
            res.converged = d.lpNorm<Eigen::Infinity>() <= 10.0 * tol;
            break;
        }
        x = xt;
        gradient_mode = false;  // progress made: back to Newton
    }
    res.prescribed_reached = !bc_pending;
    if (!res.prescribed_reached) res.converged = false;
    s.v = (x - s.x) / h;
    s.x = x;
    return res;
}

bool Simulation::advance(double t0, double h, int depth, StepReport& report) {
    const Eigen::VectorXd x0 = m_state.x, v0 = m_state.v;
    const StepResult r = solve_step(t0, h);
    report.newton_iterations += r.iterations;
    report.linear_iterations += r.linear_iterations;
    report.energy_evaluations += r.energy_evaluations;
    if (r.converged) {
        ++report.substeps;
        return true;
    }
    if (depth >= m_options.solver.max_substep_depth) {
        ++report.substeps;
        return false;  // keep the valid but unconverged iterate
    }
    m_state.x = x0;
    m_state.v = v0;
    const bool a = advance(t0, 0.5 * h, depth + 1, report);
    const bool b = advance(t0 + 0.5 * h, 0.5 * h, depth + 1, report);
    return a && b;
}

StepReport Simulation::step() {
    const double start = now_seconds();
    StepReport rep;
    rep.substeps = 0;
    const double t0 = m_state.step * m_options.dt;
    rep.converged = advance(t0, m_options.dt, 0, rep);
    ++m_state.step;
    m_state.time = m_state.step * m_options.dt;
    for (std::size_t g = 0; g < m_options.prescribed.size(); ++g) {
        const PrescribedGroup& grp = m_options.prescribed[g];
        if (m_state.time > grp.release_time + 1e-9 * m_options.dt) continue;
        for (std::size_t k = 0; k < grp.vertices.size(); ++k) {
            const Vec3 p = grp.motion.position(m_state.anchors[g][k], m_state.time);
            rep.prescribed_error = std::max(rep.prescribed_error, (m_state.position(grp.vertices[k]) - p).norm());
        }
    }
    rep.seconds = now_seconds() - start;
    sync_mesh();
    std::fill(m_state.remeshed.begin(), m_state.remeshed.end(), 0);
    if (m_hook) {
        const double r0 = now_seconds();
        if (auto update = m_hook->after_step(m_state)) {
            rep.transfer = apply_remesh(*update);
            rep.remeshed = true;
            rep.remeshed_volume = update->remeshed_volume;
        }
        rep.remesh_seconds = now_seconds() - r0;
    }
    return rep;
}

}  // namespace elastic_sim

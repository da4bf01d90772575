/// @file transfer.cpp
/// @brief Carrying the simulation state across a remesh (field notes §2):
/// P1 for per-vertex fields, P0 volume-overlap remap for the per-tet rest
/// metric and rest-volume density, cavity momentum correction.
#include <elastic_sim/simulation.hpp>
#include "linear_system.hpp"

#include <remesh/error.hpp>

#include <Eigen/Dense>

#include <cmath>

namespace elastic_sim {

TetRest rest_from_metric(const Mat3& Ds, const Mat3& B) {
    // Rest edges Dm with DmᵀDm = DsᵀBDs: the upper Cholesky factor (positive
    // diagonal, so det Dm > 0 and the rest tet is positively oriented).
    const Mat3 gram = Ds.transpose() * B * Ds;
    Eigen::LLT<Mat3> llt(gram);
    if (llt.info() != Eigen::Success) throw SimulationError("rest metric transfer: Gram matrix is not positive definite");
    const Mat3 Dm = llt.matrixU();
    TetRest r;
    r.Dm_inv = Dm.inverse();
    r.volume = Dm.determinant() / 6.0;
    return r;
}

namespace {

/// Rest metric B = F⁻ᵀF⁻¹ and rest-volume density 1/J of every tet.
void rest_fields(const Simulation& sim, std::vector<Mat3>& B, std::vector<double>& density) {
    const int nt = sim.state().num_tets();
    B.resize(nt);
    density.resize(nt);
    for (int t = 0; t < nt; ++t) {
        const Mat3 Finv = sim.deformation_gradient(t).inverse();
        B[t] = Finv.transpose() * Finv;
        density[t] = 1.0 / sim.deformation_gradient(t).determinant();
    }
}

double elastic_energy(const Simulation& sim) {
    double e = 0.0;
    for (int t = 0; t < sim.state().num_tets(); ++t)
        e += sim.state().rest[t].volume * energy_density(sim.options().material, sim.deformation_gradient(t));
    return e;
}

}  // namespace

TransferReport Simulation::apply_remesh(const RemeshUpdate& up) {
    TransferReport rep;
    SimState& s = m_state;
    const int old_n = s.num_vertices(), old_t = s.num_tets();
    rep.elastic_energy_before = elastic_energy(*this);
    std::vector<Mat3> B_old;
    std::vector<double> dens_old;
    rest_fields(*this, B_old, dens_old);
    double rest_volume_old = 0.0;
    for (const TetRest& r : s.rest) rest_volume_old += r.volume;
    const Vec3 p_old = momentum();

    remesh::TetMesh mesh;
    try {
        mesh = remesh::TetMesh::from_data(up.mesh);
    } catch (const remesh::Error& e) {
        throw SimulationError(std::string("remesh produced an invalid mesh: ") + e.what());
    }
    const remesh::MeshData d = mesh.to_data();
    const int n = static_cast<int>(d.points.size()), nt = static_cast<int>(d.tets.size());

    // P1 fields.
    Eigen::SparseMatrix<double> P1(n, old_n), P0(nt, old_t);
    P1.setFromTriplets(up.transfer.vertex_weights.begin(), up.transfer.vertex_weights.end());
    P0.setFromTriplets(up.transfer.tet_weights.begin(), up.transfer.tet_weights.end());
    auto map3 = [&](const Eigen::VectorXd& f) {
        Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> F(f.data(), 3, old_n);
        Eigen::VectorXd out(3 * n);
        Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>> O(out.data(), 3, n);
        O = (P1 * F.transpose()).transpose();
        return out;
    };
    Eigen::VectorXd v = map3(s.v), x_initial = map3(s.x_initial);

    // Prescribed vertices: a new vertex belongs to a group if it is an old
    // member carried with weight 1 (remeshers keep fixed vertices).
    Eigen::SparseMatrix<double, Eigen::RowMajor> P1r = P1;
    std::vector<int> old_to_new(old_n, -1);
    for (int j = 0; j < n; ++j)
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P1r, j); it; ++it)
            if (P1r.row(j).nonZeros() == 1 && it.value() == 1.0) old_to_new[it.col()] = j;
    for (std::size_t g = 0; g < m_options.prescribed.size(); ++g) {
        PrescribedGroup& grp = m_options.prescribed[g];
        std::vector<int> verts;
        std::vector<Vec3> anchors;
        for (std::size_t k = 0; k < grp.vertices.size(); ++k)
            if (old_to_new[grp.vertices[k]] >= 0) {
                verts.push_back(old_to_new[grp.vertices[k]]);
                anchors.push_back(s.anchors[g][k]);
            }
        grp.vertices = std::move(verts);
        s.anchors[g] = std::move(anchors);
    }

    // P0 fields: rest metric (then rescaled to the conservatively remapped
    // rest-volume density, so Σ rest volume = mass is conserved).
    std::vector<TetRest> rest(nt);
    std::vector<Mat3> B_new(nt, Mat3::Zero());
    std::vector<double> dens_new(nt, 0.0);
    Eigen::SparseMatrix<double, Eigen::RowMajor> P0r = P0;
    for (int j = 0; j < nt; ++j) {
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P0r, j); it; ++it) {
            B_new[j] += it.value() * B_old[it.col()];
            dens_new[j] += it.value() * dens_old[it.col()];
        }
        const auto& tv = d.tets[j];
        const Mat3 Ds = edge_matrix(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]);
        const double det_b = B_new[j].determinant();
        if (!(det_b > 0.0) || !(dens_new[j] > 0.0)) throw SimulationError("remesh: tet " + std::to_string(j) + " has no transferred rest state");
        B_new[j] *= std::cbrt(dens_new[j] * dens_new[j] / det_b);
        rest[j] = rest_from_metric(Ds, B_new[j]);
        // A tet carried 1:1 keeps its rest shape (the metric route above is
        // exact for it). A changed tet takes its rest shape from the rest
        // positions of its vertices when that is valid: the rest mesh stays
        // compatible (no residual stress is invented, so the body can return
        // to its rest shape; §9.4's artificial diffusion is what averaging
        // the metric of neighbouring tets causes), and it is exact wherever
        // the deformation is affine over the cavity.
        const bool kept = P0r.row(j).nonZeros() == 1 && !(j < static_cast<int>(up.changed_tets.size()) && up.changed_tets[j]);
        if (kept || m_options.rest_transfer != RestTransfer::rest_positions) continue;
        const Vec3 X[4] = {x_initial.segment<3>(3 * tv[0]), x_initial.segment<3>(3 * tv[1]), x_initial.segment<3>(3 * tv[2]),
                           x_initial.segment<3>(3 * tv[3])};
        const Mat3 Dm = edge_matrix(X[0], X[1], X[2], X[3]);
        const double vol = Dm.determinant() / 6.0;
        // Valid: positive, and within a factor 2 of the metric's rest volume
        // (the rest-space image of a cavity that straddles a strongly
        // non-affine region can be a sliver or inverted).
        if (vol > 0.5 * rest[j].volume && vol < 2.0 * rest[j].volume) {
            const Mat3 F = Ds * Dm.inverse();
            if (F.determinant() > m_options.solver.min_J * 10.0) {
                rest[j] = make_tet_rest(X[0], X[1], X[2], X[3]);
                ++rep.rest_from_positions;
                continue;
            }
        }
        ++rep.rest_from_metric;
    }
    // Diffusion measure: ∫ ‖B_old − B'‖² over the overlaps, B' the rest
    // metric each new tet really got (averaged, or from rest positions).
    double l2 = 0.0;
    for (int j = 0; j < nt; ++j) {
        const auto& tv = d.tets[j];
        const Mat3 Ds = edge_matrix(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]);
        const double vol = Ds.determinant() / 6.0;
        const Mat3 Finv = (Ds * rest[j].Dm_inv).inverse();
        const Mat3 B = Finv.transpose() * Finv;
        for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(P0r, j); it; ++it)
            l2 += vol * it.value() * (B_old[it.col()] - B).squaredNorm();
    }
    rep.metric_l2_change = std::sqrt(l2);

    // Commit the new state.
    s.tets = d.tets;
    s.rest = std::move(rest);
    s.x.resize(3 * n);
    for (int i = 0; i < n; ++i) s.x.segment<3>(3 * i) = d.points[i];
    s.v = std::move(v);
    s.x_initial = std::move(x_initial);
    s.mesh = std::move(mesh);
    s.remeshed = up.changed_tets;
    s.remeshed.resize(nt, 0);
    refresh_topology();  // mass, areas, pattern; the next solve re-analyses
    sync_mesh();

    // Momentum fix: spread Δp over the vertices of changed tets by mass.
    Vec3 dp = p_old - momentum();
    double cavity_mass = 0.0;
    std::vector<std::uint8_t> in_cavity(n, 0);
    for (int j = 0; j < nt; ++j)
        if (s.remeshed[j])
            for (int k = 0; k < 4; ++k) in_cavity[s.tets[j][k]] = 1;
    for (int i = 0; i < n; ++i)
        if (in_cavity[i]) cavity_mass += s.mass(i);
    if (cavity_mass <= 0.0) {
        std::fill(in_cavity.begin(), in_cavity.end(), 1);
        cavity_mass = s.mass.sum();
    }
    for (int i = 0; i < n; ++i)
        if (in_cavity[i]) s.v.segment<3>(3 * i) += dp / cavity_mass;
    rep.momentum_correction = dp.norm();

    double rest_volume_new = 0.0;
    for (const TetRest& r : s.rest) rest_volume_new += r.volume;
    rep.rest_volume_error = std::abs(rest_volume_new - rest_volume_old) / rest_volume_old;
    rep.elastic_energy_after = elastic_energy(*this);
    return rep;
}

}  // namespace elastic_sim

/// @file simulation.cpp
/// @brief Setup, energies and the backward Euler step (projected Newton on
/// the incremental potential, field notes §3 "Time integration").
#include <elastic_sim/simulation.hpp>
#include "linear_system.hpp"

#include <remesh/error.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace elastic_sim {

Vec3 PrescribedMotion::position(const Vec3& anchor, double t) const {
    Vec3 p = anchor;
    if (!angle.times.empty()) p = center + Eigen::AngleAxisd(angle.at(t)(0), axis) * (anchor - center);
    if (!translation.times.empty()) p += translation.at(t);
    return p;
}

namespace {

void validate(const SimulationOptions& o) {
    const Material& m = o.material;
    if (!(m.youngs_modulus > 0.0)) throw SimulationError("material: youngs_modulus must be > 0");
    if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5)) throw SimulationError("material: poisson_ratio must be in [0, 0.5)");
    if (!(m.density > 0.0)) throw SimulationError("material: density must be > 0");
    if (!(o.dt > 0.0)) throw SimulationError("dt must be > 0");
    if (!(o.damping_mass >= 0.0 && o.damping_stiffness >= 0.0)) throw SimulationError("damping must be >= 0");
    for (const Plane& p : o.planes)
        if (!(std::abs(p.normal.norm() - 1.0) < 1e-9)) throw SimulationError("plane " + p.name + ": normal is not a unit vector");
}

}  // namespace

Simulation::Simulation(const remesh::MeshData& rest_mesh, SimulationOptions options)
    : m_options(std::move(options)), m_system(std::make_unique<LinearSystem>()), m_hook(std::make_shared<NullRemeshHook>()) {
    validate(m_options);
    try {
        m_state.mesh = remesh::TetMesh::from_data(rest_mesh);
    } catch (const remesh::Error& e) {
        throw SimulationError(std::string("invalid mesh: ") + e.what());
    }
    const remesh::MeshData d = m_state.mesh.to_data();
    const int n = static_cast<int>(d.points.size());
    m_state.tets = d.tets;
    m_state.x.resize(3 * n);
    for (int i = 0; i < n; ++i) m_state.x.segment<3>(3 * i) = d.points[i];
    m_state.v = Eigen::VectorXd::Zero(3 * n);
    m_state.x_initial = m_state.x;
    m_state.rest.resize(d.tets.size());
    for (std::size_t t = 0; t < d.tets.size(); ++t) {
        const auto& tv = d.tets[t];
        m_state.rest[t] = make_tet_rest(d.points[tv[0]], d.points[tv[1]], d.points[tv[2]], d.points[tv[3]]);
    }
    m_length = m_state.mesh.bbox_diagonal();
    m_auto_stiffness = 100.0 * m_options.material.youngs_modulus / m_length;
    for (PrescribedGroup& g : m_options.prescribed) {
        std::vector<Vec3> anchors;
        for (int i : g.vertices) {
            if (i < 0 || i >= n) throw SimulationError("prescribed group " + g.name + ": vertex " + std::to_string(i) + " out of range");
            anchors.push_back(m_state.position(i));
        }
        m_state.anchors.push_back(std::move(anchors));
    }
    m_state.remeshed.assign(d.tets.size(), 0);
    refresh_topology();
    sync_mesh();
}

Simulation::~Simulation() = default;
Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;

void Simulation::refresh_topology() {
    SimState& s = m_state;
    const int n = static_cast<int>(s.x.size() / 3);
    s.mass = Eigen::VectorXd::Zero(n);
    const double rho = m_options.material.density;
    for (std::size_t t = 0; t < s.tets.size(); ++t)
        for (int k = 0; k < 4; ++k) s.mass(s.tets[t][k]) += 0.25 * rho * s.rest[t].volume;
    // Boundary faces (outward orientation) from the mesh adjacency.
    s.boundary.clear();
    for (int t = 0; t < s.mesh.tet_capacity(); ++t) {
        if (!s.mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f)
            if (s.mesh.is_boundary_face(t, f)) s.boundary.push_back({s.mesh.face_vertices(t, f), s.mesh.face_marker(t, f)});
    }
    s.contact_area = Eigen::VectorXd::Zero(n);
    for (const auto& f : s.boundary) {
        const double area = 0.5 * (s.position(f.v[1]) - s.position(f.v[0])).cross(s.position(f.v[2]) - s.position(f.v[0])).norm();
        for (int k = 0; k < 3; ++k) s.contact_area(f.v[k]) += area / 3.0;
    }
    m_system->build(n, s.tets);
}

void Simulation::sync_mesh() {
    // Keep the remesher's view current: world positions and which vertices
    // are prescribed (VertexData::fixed: never moved or removed).
    std::vector<std::uint8_t> fixed(m_state.num_vertices(), 0);
    for (const PrescribedGroup& grp : m_options.prescribed)
        if (m_state.time <= grp.release_time + 1e-9 * m_options.dt)
            for (int i : grp.vertices) fixed[i] = 1;
    for (int i = 0; i < m_state.num_vertices(); ++i) {
        m_state.mesh.move_vertex(i, m_state.position(i));
        if (m_state.mesh.vertex_data(i).fixed != (fixed[i] != 0)) m_state.mesh.set_fixed(i, fixed[i] != 0);
    }
}

bool Simulation::is_prescribed(int i, double t) const {
    const double eps = 1e-9 * m_options.dt;
    for (std::size_t g = 0; g < m_options.prescribed.size(); ++g) {
        const PrescribedGroup& grp = m_options.prescribed[g];
        if (t > grp.release_time + eps) continue;
        if (std::find(grp.vertices.begin(), grp.vertices.end(), i) != grp.vertices.end()) return true;
    }
    return false;
}

Mat3 Simulation::deformation_gradient(int t) const {
    const auto& tv = m_state.tets[t];
    const SimState& s = m_state;
    return edge_matrix(s.position(tv[0]), s.position(tv[1]), s.position(tv[2]), s.position(tv[3])) * s.rest[t].Dm_inv;
}

double Simulation::min_J() const {
    double j = std::numeric_limits<double>::infinity();
    for (int t = 0; t < m_state.num_tets(); ++t) j = std::min(j, deformation_gradient(t).determinant());
    return j;
}

Vec3 Simulation::momentum() const {
    Vec3 p = Vec3::Zero();
    for (int i = 0; i < m_state.num_vertices(); ++i) p += m_state.mass(i) * m_state.v.segment<3>(3 * i);
    return p;
}

Eigen::VectorXd Simulation::elastic_forces() const {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(m_state.x.size());
    Vec12 g;
    for (int t = 0; t < m_state.num_tets(); ++t) {
        const auto& tv = m_state.tets[t];
        const SimState& s = m_state;
        const Mat3 Ds = edge_matrix(s.position(tv[0]), s.position(tv[1]), s.position(tv[2]), s.position(tv[3]));
        element_energy_gradient(m_options.material, s.rest[t], Ds, g, nullptr, false);
        for (int k = 0; k < 4; ++k) f.segment<3>(3 * tv[k]) -= g.segment<3>(3 * k);
    }
    return f;
}

EnergyBreakdown Simulation::energies() const {
    const SimState& s = m_state;
    EnergyBreakdown e;
    for (int i = 0; i < s.num_vertices(); ++i) {
        e.kinetic += 0.5 * s.mass(i) * s.v.segment<3>(3 * i).squaredNorm();
        e.gravity -= s.mass(i) * m_options.gravity.dot(s.position(i));
    }
    for (int t = 0; t < s.num_tets(); ++t) e.elastic += s.rest[t].volume * energy_density(m_options.material, deformation_gradient(t));
    for (const Plane& p : m_options.planes) {
        if (!p.active(s.time)) continue;
        const double k = p.stiffness > 0.0 ? p.stiffness : m_auto_stiffness;
        const Vec3 q = p.point.at(s.time);
        for (int i = 0; i < s.num_vertices(); ++i) {
            const double depth = p.normal.dot(q - s.position(i));
            if (depth > 0.0) e.contact += 0.5 * k * s.contact_area(i) * depth * depth;
        }
    }
    return e;
}

}  // namespace elastic_sim

#pragma once
/// @file simulation.hpp
/// @brief Lagrangian elastic FEM on linear tets: lumped mass, gravity,
/// Rayleigh damping, penalty contact with moving planes, prescribed vertices,
/// implicit backward Euler posed as energy minimisation (incremental
/// potential) and solved by projected Newton with an inversion-free
/// backtracking line search.
///
/// DESIGN: per-tet rest state. Each tet stores its own rest shape (Dm⁻¹ and
/// rest volume); every vertex also carries its rest-space position
/// (SimState::x_initial, P1-transferred). A tet created or altered by a
/// remesh (§9.4: remeshing happens in world space only) gets its rest shape
/// from the rest positions of its vertices (RestTransfer::rest_positions,
/// Wicke et al. 2010): the rest configuration stays one compatible mesh, so
/// no residual strain is invented — the crushed ball's dent after release
/// is 1.48 % instead of 3.56 % with metric averaging. Where that rest-space
/// image is invalid (inverted, or off by more than 2x in volume) it falls
/// back to the volume-overlap average of the world-frame rest metric
/// B = F⁻ᵀF⁻¹ and rest-volume density 1/J (RestTransfer::rest_metric,
/// Bargteil et al. 2007): always valid (B is SPD) and rotation-free, but it
/// averages neighbouring strains (artificial diffusion, measured by
/// TransferReport::metric_l2_change and the energy jump).

#include <elastic_sim/fem.hpp>
#include <elastic_sim/path.hpp>
#include <elastic_sim/remesh_hook.hpp>

#include <remesh/tet_mesh.hpp>

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace elastic_sim {

/// @brief A contact plane n·x ≥ n·p(t): the body is pushed to the side the
/// normal points to, by the penalty ½ κ A_i max(0, n·(p − x_i))² per vertex
/// (A_i: boundary area of the vertex), i.e. a pressure κ·depth.
struct Plane {
    std::string name;
    Vec3 normal = Vec3::UnitZ();  ///< unit normal (into the free side)
    Keyframes3 point;             ///< a point of the plane over time
    double stiffness = 0.0;       ///< κ [Pa/m]; 0 = automatic (100 E / body size)
    double active_from = -std::numeric_limits<double>::infinity();
    double active_until = std::numeric_limits<double>::infinity();
    /// @brief True if the plane acts at time t.
    bool active(double t) const { return t >= active_from && t <= active_until; }
};

/// @brief Rigid motion of a prescribed vertex group:
/// x(t) = anchor' with anchor' = c + R(axis, angle(t)) (anchor − c) + translation(t).
struct PrescribedMotion {
    Keyframes3 translation;          ///< displacement over time (empty = none)
    Vec3 center = Vec3::Zero();      ///< rotation centre c
    Vec3 axis = Vec3::UnitZ();       ///< unit rotation axis
    Keyframes1 angle;                ///< rotation angle [rad] over time (empty = none)
    /// @brief Position at time t of a vertex whose position at t = 0 is anchor.
    Vec3 position(const Vec3& anchor, double t) const;
};

/// @brief Vertices moved on a prescribed path until release_time, free after.
struct PrescribedGroup {
    std::string name;
    std::vector<int> vertices;       ///< vertex indices
    PrescribedMotion motion;
    double release_time = std::numeric_limits<double>::infinity();
};

/// @brief Which linear solver a Newton iteration uses.
enum class LinearSolverKind {
    automatic,  ///< direct up to SolverOptions::direct_max_dofs DOFs, else cg
    direct,     ///< Eigen SimplicialLDLT; analyzePattern once per topology
    cg,         ///< Eigen ConjugateGradient, block-Jacobi preconditioner
};

/// @brief Newton / line search / linear solver settings.
struct SolverOptions {
    /// Converged when ‖Δx‖∞ / h ≤ tolerance · L (L: body bounding box diagonal, per second).
    double newton_tolerance = 1e-4;
    int max_newton_iterations = 40;
    double armijo = 1e-4;               ///< sufficient-decrease constant
    double max_shrink = 0.1;            ///< a line-search step may shrink a tet's J by at most this factor
    double min_J = 1e-6;                ///< and never below this J (keeps orientation far above round-off)
    bool project_hessian = true;        ///< per-element PSD projection (projected Newton)
    LinearSolverKind linear_solver = LinearSolverKind::automatic;
    int direct_max_dofs = 1500;         ///< automatic: direct at or below this size (CG is faster above)
    double cg_tolerance = 1e-3;         ///< relative residual of the inner CG solve
    int cg_max_iterations = 2000;
    int max_substep_depth = 5;          ///< a failed step is retried as 2, 4, ... 2^depth substeps
};

/// @brief How the per-tet rest shape of a remeshed tet is rebuilt (see DESIGN).
enum class RestTransfer {
    /// From the rest-space positions of its vertices (P1 transfer of the
    /// rest positions, Wicke et al. 2010); falls back to rest_metric for a tet
    /// whose rest-space image is inverted or far off the metric's volume.
    rest_positions,
    /// From the volume-overlap average of the rest metric (P0, Bargteil et al. 2007).
    rest_metric,
};

/// @brief Everything that defines the physics of a run.
struct SimulationOptions {
    Material material;
    double dt = 0.01;                         ///< time step h [s]
    Vec3 gravity = Vec3(0.0, 0.0, -9.81);     ///< [m/s²]
    double damping_mass = 0.0;                ///< Rayleigh α: damping force −α M v
    double damping_stiffness = 0.0;           ///< Rayleigh β: damping force −β K(x_n) v
    std::vector<Plane> planes;
    std::vector<PrescribedGroup> prescribed;
    SolverOptions solver;
    RestTransfer rest_transfer = RestTransfer::rest_positions;
};

/// @brief The simulated state. Positions and velocities are stacked
/// vertex-major (x0,y0,z0,x1,...); indices are compact (0..n−1).
struct SimState {
    std::vector<remesh::TetVertices> tets;    ///< positively oriented in world and rest space
    std::vector<TetRest> rest;                ///< per tet rest shape
    Eigen::VectorXd x;                        ///< world positions (3n)
    Eigen::VectorXd v;                        ///< velocities (3n)
    /// Rest-space position of every vertex: positions at t = 0, carried by
    /// the P1 (barycentric) transfer; the rest shape of a remeshed tet
    /// (RestTransfer::rest_positions) and the displacement output.
    Eigen::VectorXd x_initial;
    Eigen::VectorXd mass;                     ///< lumped mass per vertex (n)
    Eigen::VectorXd contact_area;             ///< boundary area per vertex (n), 0 inside
    std::vector<remesh::MarkedFace> boundary; ///< boundary triangles
    /// Per prescribed group, the anchor (t = 0 position) of each of its vertices.
    std::vector<std::vector<Vec3>> anchors;
    std::vector<std::uint8_t> remeshed;       ///< per tet: changed by the last remesh
    remesh::TetMesh mesh;                     ///< topology with the current world positions, for the remesher
    double time = 0.0;
    long step = 0;

    int num_vertices() const { return static_cast<int>(mass.size()); }
    int num_tets() const { return static_cast<int>(tets.size()); }
    Vec3 position(int i) const { return x.segment<3>(3 * i); }
};

/// @brief Energies of a state (joules).
struct EnergyBreakdown {
    double kinetic = 0.0;
    double elastic = 0.0;
    double gravity = 0.0;   ///< −Σ m_i g·x_i
    double contact = 0.0;   ///< penalty energy of the active planes
    double total() const { return kinetic + elastic + gravity + contact; }
};

/// @brief What one call of Simulation::step did.
struct StepReport {
    int newton_iterations = 0;   ///< summed over substeps
    int linear_iterations = 0;   ///< CG iterations (0 for the direct solver)
    int energy_evaluations = 0;  ///< line-search energy evaluations
    int substeps = 1;
    bool converged = true;       ///< every substep met the Newton tolerance
    double prescribed_error = 0; ///< max distance of a prescribed vertex from its path
    double seconds = 0.0;        ///< wall time of the physics
    bool remeshed = false;       ///< the hook replaced the mesh
    double remesh_seconds = 0.0;
    double remeshed_volume = 0.0;
    TransferReport transfer;
};

/// @brief Raised for impossible inputs (bad mesh, bad options).
class SimulationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class LinearSystem;

/// @brief Owns the state and advances it by backward Euler steps.
class Simulation {
public:
    /// @brief Builds the simulation on @p rest_mesh (positions = rest shape =
    /// initial world positions, zero velocity).
    /// @throws SimulationError on an invalid mesh or options.
    Simulation(const remesh::MeshData& rest_mesh, SimulationOptions options);
    ~Simulation();
    Simulation(Simulation&&) noexcept;
    Simulation& operator=(Simulation&&) noexcept;

    /// @brief One backward Euler step of size options().dt, then the remesh
    /// hook. Never leaves an inverted tet: a step that cannot converge is
    /// retried with substeps, and a non-converged result is flagged.
    StepReport step();

    /// @brief Replace the mesh and carry every field across (see DESIGN).
    /// Redoes the symbolic analysis of the linear solver.
    TransferReport apply_remesh(const RemeshUpdate& update);

    /// @brief Install the hook called after every step (default: NullRemeshHook).
    void set_remesh_hook(std::shared_ptr<RemeshHook> hook) { m_hook = std::move(hook); }

    const SimState& state() const { return m_state; }
    /// @brief Mutable state, for tests (set velocities, perturb positions).
    /// Call refresh_topology() after changing tets or rest shapes.
    SimState& mutable_state() { return m_state; }
    const SimulationOptions& options() const { return m_options; }

    /// @brief Energies of the current state (plane positions at state().time).
    EnergyBreakdown energies() const;
    /// @brief Total linear momentum Σ m_i v_i.
    Vec3 momentum() const;
    /// @brief Elastic forces −∇(Σ VΨ) at the current positions (3n).
    Eigen::VectorXd elastic_forces() const;
    /// @brief Deformation gradient of tet t.
    Mat3 deformation_gradient(int t) const;
    /// @brief Smallest J = det F over all tets.
    double min_J() const;
    /// @brief True if vertex i is prescribed at time t.
    bool is_prescribed(int i, double t) const;
    /// @brief Rebuild mass, areas and the sparsity pattern after the state's
    /// topology or rest shapes were changed by hand.
    void refresh_topology();

private:
    struct StepResult {
        bool converged = false;
        bool prescribed_reached = true;
        int iterations = 0;
        int linear_iterations = 0;
        int energy_evaluations = 0;
    };
    StepResult solve_step(double t0, double h);
    bool advance(double t0, double h, int depth, StepReport& report);
    void sync_mesh();  // positions and fixed flags of m_state.mesh

    SimulationOptions m_options;
    SimState m_state;
    std::unique_ptr<LinearSystem> m_system;
    std::shared_ptr<RemeshHook> m_hook;
    double m_length = 1.0;          // bounding box diagonal of the rest mesh
    double m_auto_stiffness = 0.0;  // contact stiffness when a plane gives 0
};

/// @brief Rest-metric transfer helper (exposed for tests): rest shape of a
/// tet with edge matrix Ds whose rest metric is B (SPD), i.e. the tet whose
/// edges Dm satisfy DmᵀDm = DsᵀBDs.
TetRest rest_from_metric(const Mat3& Ds, const Mat3& B);

}  // namespace elastic_sim

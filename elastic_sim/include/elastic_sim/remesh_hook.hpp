#pragma once
/// @file remesh_hook.hpp
/// @brief The coupling point between the simulation and a remesher: after
/// every step a RemeshHook sees the state and may hand back a new mesh with
/// transfer maps; Simulation::apply_remesh carries every field across.
///
/// State carried across a remesh (see DESIGN in simulation.hpp): per-vertex
/// fields (velocity, rest-space position, prescribed membership) are
/// piecewise linear (P1, vertex_weights); a changed tet's rest shape comes
/// from its vertices' rest positions, or, as fallback, from the P0
/// (tet_weights) average of the rest metric B = F⁻ᵀF⁻¹ and density 1/J.

#include <remesh/mesh_data.hpp>

#include <Eigen/SparseCore>

#include <cstdint>
#include <optional>
#include <vector>

namespace elastic_sim {

struct SimState;

/// @brief How the new mesh relates to the old one (field notes §2,
/// "Transfer-map API"). Rows of both maps sum to 1.
struct TransferMap {
    /// P1 weights (new vertex j, old vertex i, w): barycentric coordinates of
    /// the new vertex's world position in an old tet (1 for kept vertices).
    std::vector<Eigen::Triplet<double>> vertex_weights;
    /// P0 weights (new tet j, old tet i, w) with w = |T_i ∩ T'_j| / |T'_j|
    /// (volume overlap in world space; 1 for kept tets).
    std::vector<Eigen::Triplet<double>> tet_weights;
};

/// @brief A replacement mesh produced by a remesher.
struct RemeshUpdate {
    remesh::MeshData mesh;                    ///< new compact mesh at the current world positions, positive tets
    TransferMap transfer;                     ///< new ← old maps
    std::vector<std::uint8_t> changed_tets;   ///< per new tet: 1 if created or altered in this remesh
    double remeshed_volume = 0.0;             ///< world volume of the replaced or altered tets
    double seconds = 0.0;                     ///< wall time spent remeshing
};

/// @brief What apply_remesh measured about the transfer (artificial
/// diffusion is made measurable here).
struct TransferReport {
    double elastic_energy_before = 0.0;  ///< Σ VΨ on the old mesh
    double elastic_energy_after = 0.0;   ///< Σ VΨ on the new mesh, same world positions
    /// L2 distance between the old and new rest-metric fields,
    /// sqrt(Σ_j Σ_i |T_i∩T'_j| ‖B_i − B'_j‖²_F), exact for P0 fields given the
    /// overlap weights; zero when nothing is averaged (diffusion measure).
    double metric_l2_change = 0.0;
    double rest_volume_error = 0.0;      ///< relative change of Σ rest volume (mass)
    double momentum_correction = 0.0;    ///< |Δp| removed by the cavity momentum fix
    int rest_from_positions = 0;         ///< changed tets whose rest shape came from rest positions
    int rest_from_metric = 0;            ///< changed tets whose rest shape came from the averaged metric
};

/// @brief Called by Simulation::step after every completed step.
class RemeshHook {
public:
    virtual ~RemeshHook() = default;
    /// @brief Look at the state (its TetMesh holds the current world
    /// positions) and return a replacement mesh, or nullopt to keep it.
    virtual std::optional<RemeshUpdate> after_step(const SimState& state) = 0;
};

/// @brief The hook of `--remesh none`: never changes the mesh.
class NullRemeshHook final : public RemeshHook {
public:
    std::optional<RemeshUpdate> after_step(const SimState&) override { return std::nullopt; }
};

}  // namespace elastic_sim

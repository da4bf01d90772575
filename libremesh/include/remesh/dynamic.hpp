#pragma once
/// @file dynamic.hpp
/// @brief Dynamic mesh improvement and the step API for simulators
/// (reference ch. 8, Listing 8.1).
///
/// A DynamicMesher owns a tet mesh whose vertices follow a simulation. Each
/// step the caller hands it the new vertex positions; the mesher repairs only
/// the tets whose dihedral angles left the bounds, changing as little of the
/// mesh as it can, and returns the new mesh with transfer maps that carry
/// per-tet fields (strain, plastic state) and per-vertex fields (velocity,
/// rest position) from the old mesh to the new one.
///
/// Indices: vertices and tets are numbered 0..n-1 as in mesh(). A step's
/// positions are given in the numbering of the mesh returned by the previous
/// step (or the constructor's), and the StepResult's maps go from that
/// numbering to the new one.
///
/// @code
///   remesh::DynamicMesher mesher(mesh_data);          // bounds 10-170 deg
///   for (...) {
///       simulate(positions, strain);                  // move the vertices
///       remesh::StepResult r = mesher.step(positions);
///       strain    = remesh::transfer_tet_field(r.transfer, strain, 9);
///       velocity  = remesh::transfer_vertex_field(r.transfer, velocity, 3);
///       positions = r.mesh.points;                    // may have new vertices
///   }
/// @endcode

#include <remesh/export.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/options.hpp>
#include <remesh/quality.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace remesh {

/// Which repair runs in a step.
enum class DynamicSchedule {
    dynamic,  ///< Listing 8.1: repair each bad tet locally (default)
    static_until_bounds,  ///< the static schedule of improve_mesh, stopped once the bounds hold (§9.4 comparison)
    none,     ///< only move the vertices and measure (what happens without remeshing)
};
/// "dynamic", "static" or "none": the value of `remesh deform --schedule`
/// and of the Python module's schedule= keyword.
REMESH_API const char* dynamic_schedule_name(DynamicSchedule s);
/// Inverse of dynamic_schedule_name.
/// @throws OptionError listing the valid names.
REMESH_API DynamicSchedule parse_dynamic_schedule(const std::string& name);

/// Tuning knobs of the dynamic repair; the defaults are the measured best
/// (docs/performance.md).
struct DynamicTuning {
    int max_rounds = 10;                   ///< Listing 8.1: rounds of ImproveTet per bad tet, >= 1
    double topological_mean_gain = 0.005;  ///< §8.2.1: thresholded-mean gain that counts as progress, >= 0
    /// Spire guard (§2.1: spires have good dihedral angles and almost no
    /// volume). No repair operation leaves a tet it creates or reshapes with a
    /// volume-length measure (§2.1.3, 1 for the equilateral tet) below
    /// min(min_volume_length, the worst one among the tets it replaces). The
    /// dihedral bounds alone admit spires, and the slightest motion across
    /// one inverts it: without the guard, repairs of a strongly sheared mesh
    /// pile them up until every sub-step is cut short by one (cube1k twisted
    /// a full turn in 30 steps and back: hundreds of spires, then inverted
    /// tets from step 40; with the guard, none). In [0, 1); 0: off.
    double min_volume_length = 0.003;
    /// In (0, 1): how far toward the first inversion a sub-step goes
    /// (DynamicOptions::max_substeps).
    double substep_margin = 0.5;
    /// Work cap of a step: once the mesh holds max_tet_growth × the tets it
    /// had when the step started, no further bad tet is attempted in any of
    /// its sub-steps (the step reports what stays out of bounds instead of
    /// growing the mesh). Finite, >= 1.
    double max_tet_growth = 1.5;
    /// Work cap of a step, against a motion that the repair cannot keep up
    /// with (rough per-vertex noise, tets inverted step after step): once the
    /// step's repairs have done max_step_work × (tets when the step started)
    /// work, no further bad tet is attempted in any of its sub-steps. Work:
    /// the tets of ImproveTet's set A (Listing 8.1) summed over the passes
    /// it runs, counted for the calls that changed the mesh; a step of a
    /// smooth motion does less than 2 per tet (docs/api.md, "Bounded work").
    /// Keeps a step's cost linear in the mesh. Finite, > 0.
    double max_step_work = 20.0;
};

/// Options of DynamicMesher. The defaults follow the reference's dynamic
/// experiments (ch. 9): dihedral angles kept within 10-170 degrees, min-sine
/// objective, quadric boundary smoothing (a deforming body's faces are not
/// flat). The parts shared with ImproveOptions are in options.hpp.
struct DynamicOptions {
    double min_dihedral = 10.0;   ///< degrees, in [0, 70.5); tets with a smaller dihedral angle are repaired
    double max_dihedral = 170.0;  ///< degrees, in (70.5, 180]; tets with a larger dihedral angle are repaired
    /// If > 0, the bound is a quality value instead: tets with quality below
    /// it (under `quality`) are repaired and the angle bounds are ignored.
    double min_quality = 0.0;
    QualityOptions quality{Measure::min_sine, 0.7};  ///< objective the operations maximize
    /// How boundary vertices may move: quadric, with boundary flips across
    /// folds of up to 20° (BoundaryOptions::flip_angle).
    BoundaryOptions boundary = BoundaryOptions::deforming_body();
    /// Which operations the repair may use (all; the flips of
    /// operations.set_topological act together in the dynamic repair's
    /// topological pass).
    OperationOptions operations{};
    /// Size limits (§6.2): with sizes.field set or sizes.keep_input on, no
    /// operation may create an edge, or change one, to a length outside
    /// [shortest, longest] × ℓ(midpoint) (defaults 0.5, 1.5); an edge the
    /// motion already pushed out of range may only move toward the range.
    /// Default: off, so the mesh may coarsen or refine locally while it is repaired.
    SizeOptions sizes{};
    /// Threads of whole-mesh work (the mesh build, the per-step scan, quality
    /// summaries) and of the repair's speculative rounds: by default the
    /// per-tet ImproveTet calls (Listing 8.1) run in speculative rounds on
    /// meshes of parallel.speculative_min_tets tets or more (counted at the
    /// step), in steps with at least 256 bad tets. Never changes a result.
    ParallelOptions parallel{};
    DynamicSchedule schedule = DynamicSchedule::dynamic;
    /// Safe sub-steps. A step moves the vertices along straight lines from
    /// their current to the given positions. If a tet would be inverted at
    /// the given positions (a prescribed motion that outruns the mesh; a
    /// simulator's own valid positions are taken at once, whatever the
    /// straight line crosses), the step goes advanced.substep_margin of the
    /// way to the first t in (0, 1] where a tet's signed volume, a cubic in
    /// the fraction t of the move, reaches 0 (confirmed with the exact
    /// orientation predicate), repairs
    /// there, and continues toward the targets — the targets of new and
    /// smoothed vertices carried by the sub-step's vertex map — until they
    /// are reached. The max_substeps-th sub-step moves the whole remaining
    /// way whatever it inverts; the step then ends inverted_input if tets
    /// stay inverted. 1 = no sub-steps (the positions are applied at once;
    /// also what DynamicSchedule::none does, having no repair to run).
    int max_substeps = 32;
    /// Fixed vertices are never smoothed, contracted or swallowed by a
    /// cavity. The tets between four fixed vertices (a clamped region) are
    /// left alone while they hold the bounds, but a repair may flip them when
    /// a bad tet against the clamp needs it (its fixed face can change no
    /// other way) or when one is out of bounds itself; no tet between fixed
    /// vertices is ever created outside the bounds. true: never remove such a
    /// tet (§9.1's experiment; tets against a clamp may then stay out of
    /// bounds — docs/architecture.md, "Tets against a clamp").
    bool keep_fixed_tets = false;
    bool transfer_maps = true;     ///< compute the transfer maps (costs time proportional to the remeshed region)
    bool check_each_step = false;  ///< run the consistency checker after every step (debug; O(mesh))
    DynamicTuning advanced{};      ///< the repair's tuning knobs
};

/// Checks options without building a mesher.
/// @throws OptionError naming the bad option.
REMESH_API void validate_dynamic_options(const DynamicOptions& options);

/// Transfer maps from the previous numbering (old) to the new one, as sparse
/// matrices in compressed-row form: row r lists (source, weight) pairs in
/// [offsets[r], offsets[r+1]). Kept tets and unmoved vertices map 1:1.
struct TransferMaps {
    /// Per new tet j: old tets i with weight |T_i ∩ T'_j| / Σ_i |T_i ∩ T'_j|
    /// (volume overlap at the current positions; rows sum to 1). Exact volume
    /// conservation of piecewise-constant fields where the domain is kept;
    /// normalized where boundary smoothing moved the boundary.
    std::vector<std::int32_t> tet_offsets;
    std::vector<std::int32_t> tet_sources;
    std::vector<double> tet_weights;
    /// Per new vertex: the old vertices of its containing old tet with
    /// barycentric weights in [0, 1] summing to 1 (a single weight 1 for a
    /// vertex that neither moved nor is new). Reproduces linear fields
    /// exactly. A vertex that quadric smoothing or a curved-face insertion put
    /// just outside the old domain gets affine extrapolation weights over the
    /// old vertices around it (sum 1, reproduce linear fields, may be
    /// negative), or the closest point of the nearest old tet when that
    /// neighbourhood is degenerate. After sub-steps: the product of their maps.
    std::vector<std::int32_t> vertex_offsets;
    std::vector<std::int32_t> vertex_sources;
    std::vector<double> vertex_weights;
    /// Per new vertex: its containing old tet, or -1 if it maps 1:1.
    std::vector<std::int32_t> vertex_old_tet;
    int old_tets = 0, old_vertices = 0;
    /// true if the step changed nothing (every map is 1:1, numbering
    /// unchanged). With DynamicOptions::transfer_maps = false the vectors are
    /// empty and this is still false after a step that changed the mesh.
    bool identity = true;
};

/// How a step ended.
enum class StepStatus {
    unchanged,       ///< every tet was within bounds; the mesh is as given
    repaired,        ///< bad tets were repaired; every tet is within bounds now
    bounds_not_met,  ///< the best valid mesh found, but some tets are still out of bounds
    inverted_input,  ///< the given positions invert tets; repaired what could be, inverted tets may remain
};
/// "unchanged", "repaired", "bounds_not_met" or "inverted_input".
REMESH_API const char* step_status_name(StepStatus s);

/// Figures of one step. Volumes are fractions of the current domain volume
/// (1.0 = 100%).
struct StepStats {
    long step = 0;              ///< 1 for the first step
    long bad_tets_before = 0;   ///< tets out of bounds at the first sub-step's positions (the given ones if substeps == 1)
    long bad_tets_after = 0;    ///< ... after the repair of the last sub-step
    long inverted_before = 0;   ///< tets with non-positive orientation at the first sub-step's positions
    long inverted_after = 0;
    long tets_changed = 0;      ///< new tets that are created or have a moved vertex
    long tets = 0, vertices = 0;
    double min_dihedral = 0.0, max_dihedral = 0.0;  ///< degrees, after repair
    double remeshed_volume = 0.0;              ///< created tets + tets with a smoothed vertex
    double remeshed_volume_topological = 0.0;  ///< created tets only (excluding smoothing)
    double cumulative_remeshed_volume = 0.0;
    double cumulative_remeshed_volume_topological = 0.0;
    double domain_volume = 0.0;  ///< absolute, after repair
    double seconds = 0.0;        ///< wall time of the step
    long operations = 0;         ///< successful local operations
    long substeps = 0;           ///< sub-steps taken (1 if the move was safe as given; DynamicOptions::max_substeps)
    long repair_work = 0;        ///< ImproveTet work of the step's repairs (DynamicTuning::max_step_work)
    /// Where the step's wall time went, summed over its sub-steps. On a large
    /// mesh with few bad tets, scan and boundary are the step's O(mesh) part
    /// (docs/performance.md, "The dynamic step at scale").
    struct Times {
        double motion = 0.0;    ///< safe fractions (the cubic per tet) and moving the vertices
        double scan = 0.0;      ///< the quality scan of every tet (per sub-step), and of what a repair touched
        double boundary = 0.0;  ///< re-reading the boundary at its current shape before a repair
        double repair = 0.0;    ///< the repair itself
        double output = 0.0;    ///< numbering, transfer maps, the result mesh
    } times;
    /// Hausdorff boundary mode: the surface of the step's repair (of its
    /// sub-steps, the one farthest relative to its bound) against the surface
    /// at that repair's start (inactive if no repair ran).
    SurfaceReport surface;
    /// Hausdorff boundary mode: tets that the repairs within the bound left
    /// out of the quality bounds, summed over the sub-steps, and repaired
    /// again with the surface free as in the quadric mode (an inverted tet is
    /// never kept to honour the bound). Non-zero: the surface may lie beyond
    /// ε there (`surface` holds the measured distance).
    long bound_relaxed_tets = 0;
};

/// Everything a step returns.
struct StepResult {
    StepStatus status = StepStatus::unchanged;
    MeshData mesh;   ///< the current mesh (compact numbering), positive tets
    std::vector<std::uint8_t> fixed;         ///< per vertex: 1 if fixed (never moved or removed)
    std::vector<std::uint8_t> changed_tets;  ///< per tet: 1 if created or reshaped by this step
    TransferMaps transfer;
    StepStats stats;
};

/// The step-callback mesher. Not thread-safe; one per mesh.
class REMESH_API DynamicMesher {
public:
    /// Builds the mesher on a valid mesh (TetMesh::from_data rules; tets are
    /// reoriented if listed negatively).
    /// @throws InvalidMeshError for an invalid mesh, OptionError for bad options.
    explicit DynamicMesher(const MeshData& mesh, DynamicOptions options = {}, Logger logger = {});
    ~DynamicMesher();
    DynamicMesher(DynamicMesher&&) noexcept;
    DynamicMesher& operator=(DynamicMesher&&) noexcept;

    /// Moves every vertex to positions[i] (current numbering; size must be
    /// mesh().points.size()), repairs out-of-bounds tets and returns the new mesh and maps.
    /// Fixed vertices are moved to the given positions too (they are the
    /// caller's prescribed motion) but are never smoothed or removed.
    /// @throws OptionError if the size is wrong or a coordinate is not finite.
    StepResult step(const std::vector<Vec3>& positions);
    /// Same, with displacements added to the current positions.
    StepResult step_displacements(const std::vector<Vec3>& displacements);
    /// Repairs at the current positions without moving anything.
    StepResult improve();

    /// Marks vertex i (current numbering) fixed or free.
    void set_fixed(int vertex, bool fixed);
    /// Sets the fixed flag of every vertex (size = number of vertices).
    void set_fixed(const std::vector<std::uint8_t>& fixed);

    /// The current mesh in compact numbering.
    const MeshData& mesh() const;
    /// Per vertex: 1 if fixed.
    const std::vector<std::uint8_t>& fixed() const;
    const DynamicOptions& options() const;
    /// Cumulative remeshed volume so far (fraction; incl. and excl. smoothing).
    double cumulative_remeshed_volume(bool including_smoothing = true) const;

private:
    struct Impl;
    std::unique_ptr<Impl> m_impl;
};

/// Applies the per-tet map to a field with `components` values per tet
/// (1 scalar, 3 vector, 9 for a 3×3 tensor row-major): new_j = Σ w_ji old_i.
/// @throws OptionError if old_values.size() != old_tets × components.
REMESH_API std::vector<double> transfer_tet_field(const TransferMaps& maps, const std::vector<double>& old_values,
                                       int components = 1);
/// Applies the per-vertex map: new_v = Σ w_vu old_u.
REMESH_API std::vector<double> transfer_vertex_field(const TransferMaps& maps, const std::vector<double>& old_values,
                                          int components = 1);
REMESH_API std::vector<Vec3> transfer_tet_field(const TransferMaps& maps, const std::vector<Vec3>& old_values);
REMESH_API std::vector<Vec3> transfer_vertex_field(const TransferMaps& maps, const std::vector<Vec3>& old_values);
REMESH_API std::vector<Mat3> transfer_tet_field(const TransferMaps& maps, const std::vector<Mat3>& old_values);
REMESH_API std::vector<Mat3> transfer_vertex_field(const TransferMaps& maps, const std::vector<Mat3>& old_values);

}  // namespace remesh

#pragma once
/// @file improve.hpp
/// @brief Static mesh improvement: the adaptive schedule of reference §4.4
/// (Listing 4.5) over smoothing, topological, contraction and insertion passes. The mesh's quality vector never gets
/// worse; every pass keeps the mesh valid.

#include <remesh/export.hpp>
#include <remesh/boundary.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/options.hpp>
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace remesh {

/// Tuning knobs of the schedule: the defaults are the measured best
/// (docs/performance.md); a user rarely needs to change them.
struct ImproveTuning {
    double worst_fraction = 0.035;  ///< contraction/insertion target the worst 3.5% of tets (Listing 4.5), in (0, 1]
    int max_rounds = 1000;          ///< cap on main-loop rounds, >= 0
    int max_failed_rounds = 3;      ///< stop after this many rounds without success (§4.3), >= 1
    /// §5.2 (most of the gain comes in the first 10-20 % of the time): a
    /// round counts as progress only if it raises the worst quality by at
    /// least this fraction of the worst's total rise since the input, or the
    /// thresholded means (summed over Table 4.1's seven) by this fraction of
    /// theirs — besides Table 4.1's absolute 1e-5 / 1e-4. Large curved meshes
    /// otherwise go on for minutes creeping up by ~1e-4 per round. Applies
    /// while the mesh has at least 2000 tets (like the schedule's other
    /// speed measures; smaller meshes get Listing 4.5's test). 0 = Listing
    /// 4.5's test alone. In [0, 1).
    double min_relative_gain = 0.01;
    /// When the rounds stall with a tet outside Listing 4.5's 40°-140° bounds
    /// and the boundary does not pin the worst tet (its quality is at least
    /// Table 4.1's fifth threshold, 25° for the sine measures): restart once
    /// from the plateau mesh regularized by size control (ideal length = its
    /// median edge, lengths kept in [0.5, 2] of it through the new rounds) and
    /// keep the result only if its worst tet is better — else the plateau mesh
    /// is restored exactly. Never with size limits of the user's
    /// (ImproveOptions::sizes). Off: Listing 4.5 alone.
    bool resize_escape = true;
    /// Goal-driven runs: with an angle goal (ImproveOptions::min_angle_goal,
    /// max_angle_goal) that at most a quarter of the tets miss, the passes
    /// first work only on those tets (contraction and insertion worst first),
    /// so that the run costs in proportion to what misses the goal; when
    /// max_failed_rounds rounds of these fail, the focus widens to one, then
    /// two vertex rings around those tets; once the widest fails too, or a
    /// quarter of the mesh misses the goal, the whole-mesh schedule takes
    /// over. Off: the whole-mesh schedule from the start.
    bool goal_focus = true;
    /// With an angle goal, smoothing stops optimizing a vertex once its star
    /// surely meets the goal (the run then costs what the goal needs). On:
    /// every vertex to its optimum, as without a goal — slower, but the tets
    /// keep a margin beyond the goal, which a mesh about to deform needs (a
    /// simulation's prepared mesh; repairs after each step).
    bool smooth_past_goal = false;
    /// The escape costs about a second run; meshes with more tets at the
    /// plateau keep it. >= 0.
    long resize_escape_max_tets = 10000;
    /// With sizes.field: run the §6.3 size-control phase first (off: limits only).
    bool size_control_phase = true;
    int size_max_rounds = 40;  ///< cap on rounds of the size-control phase, >= 0
    /// Size limits yield to quality in the desperation pass only: its
    /// contractions and insertions (Listing 4.5, on the tets outside
    /// 40°-140°) run with the limits widened to [s/F, F·l]. 0 = default:
    /// F = 3 with sizes.keep_input (s = 1 forbids any edge shorter than the
    /// median, and the worst tets of a lazy random mesh need ~0.35ℓ to be
    /// repaired), F = 1 (no relaxation) with sizes.field, whose range is the
    /// user's requirement. Must be 0 or >= 1.
    double size_relaxation = 0.0;
    /// Anisotropy (ch. 7, quality.tensor set) without size limits: run size
    /// control in isotropic space with ℓ = the median physical input edge
    /// length (s, l default 0.5, 1.5), so that tets shrink where E stretches
    /// space (diag(3,1,1): a third as long in x) — the quality measures alone
    /// are size invariant and cannot refine. Off: quality improvement in
    /// isotropic space only. With sizes.field or sizes.keep_input the tensor
    /// applies to their lengths (keep_input's ℓ is then the median
    /// isotropic-space input edge length).
    bool tensor_size_control = true;
    /// With a tensor and size control (not keep_input): approach E in n
    /// stages E^(k/n), k = 1..n, each a size-control phase plus the schedule
    /// (intermediate ones stop after one round without progress). 1
    /// (default) = E at once; 0 = auto: n = ⌈log κ / log tensor_stage_ratio⌉
    /// (1..8), κ = the largest eigenvalue ratio of E at the input's vertices.
    /// In [0, 100].
    int tensor_stages = 1;
    double tensor_stage_ratio = 1.5;  ///< anisotropy added per automatic stage (> 1)
};

/// Options of improve_mesh. Defaults follow the reference's best settings:
/// biased minimum sine, constrained boundary smoothing, every operation on.
/// The parts shared with DynamicOptions are in options.hpp.
struct ImproveOptions {
    QualityOptions quality{};      ///< objective (default biased min sine, bias 0.7) and tensor (ch. 7)
    BoundaryOptions boundary{};    ///< how boundary vertices may move (default constrained)
    OperationOptions operations{};  ///< which operations run (all)
    /// Size limits and the size-control phase (ch. 6); off by default: the
    /// schedule then coarsens or refines wherever quality gains.
    SizeOptions sizes{};
    ParallelOptions parallel{};     ///< threads and pass scheduling; the result does not depend on threads
    double min_angle_goal = 0.0;    ///< stop once the smallest dihedral angle (degrees) is at least this (0 = no goal)
    double max_angle_goal = 180.0;  ///< ... and the largest at most this (180 = no goal)
    double time_limit = 0.0;        ///< seconds; 0 = none (checked between operations: a run ends a few ms after it)
    /// 0 (default): the handles' order decides the order in which passes try
    /// their candidates. N != 0: the mesh is first renumbered by a
    /// permutation drawn from N (vertices, tets and each tet's vertex order),
    /// so that a different, still deterministic, sequence of local
    /// optimizations runs — a restart from another starting point of the
    /// hill climbing (the final quality of random meshes varies by a few
    /// degrees between seeds). The same N gives the same output. With N != 0
    /// the TetMesh is replaced by the renumbered one: earlier handles are
    /// not valid afterwards.
    std::uint64_t seed = 0;
    bool check_each_pass = false;  ///< run the consistency checker after every pass (debug)
    ImproveTuning advanced{};      ///< the schedule's tuning knobs
};

/// What size control did (all zero when it was off).
struct SizeControlReport {
    bool active = false;          ///< size limits were applied
    std::string field;            ///< description of ℓ
    double shortest = 0.0, longest = 0.0;  ///< s and l
    EdgeLengthSummary before;     ///< input edges, normalized by ℓ
    EdgeLengthSummary after_phase;  ///< after the size-control phase (== before if it did not run)
    EdgeLengthSummary after;      ///< output edges
    bool phase_ran = false;
    int phase_rounds = 0;
    long phase_contractions = 0, phase_insertions = 0;
    long phase_equalized = 0;     ///< contractions of ρ < 0.9 edges after the range held (see the architecture doc)
    double phase_seconds = 0.0;
    std::string phase_stop_reason;
    long rejections = 0;          ///< operations rejected by the size limits (whole run)
};

/// Quality after one pass, for statistics and progress (Tables 5.8-5.10).
struct PassRecord {
    std::string name;          ///< "smoothing", "topological", ...
    double elapsed = 0.0;      ///< seconds since the start of improve_mesh
    double min_dihedral = 0.0; ///< degrees
    double max_dihedral = 0.0; ///< degrees
    double worst_quality = 0.0;
    long tets = 0;
    bool success = false;      ///< §4.3: a thresholded mean rose by >= 1e-4 or the worst quality rose
    std::array<double, 7> thresholded_means{};  ///< §4.3, Table 4.1's thresholds, after the pass
    long attempts = 0;         ///< operation attempts of the run so far (a deterministic measure of work)
};

/// Attempts, successes and time of one kind of operation.
struct OperationCount {
    std::string name;
    long attempts = 0;
    long successes = 0;
    double seconds = 0.0;
};

enum class ImproveStatus {
    unchanged,  ///< nothing could be improved; the mesh is as given
    improved,   ///< the quality vector improved (or size control changed the mesh); goals (if any) not all met
    goal_met,   ///< the requested angle goals hold
};

struct ImproveResult {
    ImproveStatus status = ImproveStatus::unchanged;
    QualitySummary before, after;
    std::vector<PassRecord> passes;
    std::vector<OperationCount> operations;
    double seconds = 0.0;
    std::string stop_reason;  ///< why the schedule stopped
    std::string resize_escape;  ///< ImproveTuning::resize_escape: "" (not tried), "kept" or "discarded"
    long quality_regressions = 0;  ///< passes after which the worst quality fell (always 0 unless a bug;
                                   ///< the size-control phase may lower quality and is not counted)
    SizeControlReport size;        ///< size control, if requested
    std::string tensor;            ///< description of quality.tensor ("" if isotropic); angles are then isotropic-space
    int tensor_stages = 0;         ///< stages E^(k/n) run (ImproveTuning::tensor_stages; 0 without a tensor)
    SurfaceReport surface;         ///< the hausdorff boundary mode's distances, volume change, features
};

/// Checks options before any work: every error names the option (the field
/// of ImproveOptions) and the value it got.
/// @throws OptionError on impossible options (including sizes.keep_input
///         together with sizes.field, or sizes.shortest/longest outside
///         0 < s <= 1 <= l).
REMESH_API void validate_improve_options(const ImproveOptions& options);

/// Improves the mesh in place. Progress is reported after every pass and,
/// during a pass, about twice a second ("NAME pass: running, T s"); if the
/// callback returns false the run stops within a few operations (the mesh
/// stays valid).
/// @throws OptionError as validate_improve_options.
REMESH_API ImproveResult improve_mesh(TetMesh& mesh, const ImproveOptions& options = {}, const Logger& logger = {},
                           const ProgressCallback& progress = {});

/// The statistics of a run as one JSON object.
REMESH_API std::string improve_result_to_json(const ImproveResult& result);

}  // namespace remesh

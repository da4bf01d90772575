#pragma once
// Shared vocabulary of local operations (internal header).
//
// Every operation is a transaction on the TetMesh journal: check what can be
// checked on virtual positions, apply while journalling, verify the
// invariants of the OpContext (kept outside the operations), then commit or
// roll back. Each reports the tets it removed and created so that passes can
// maintain their working set K -> K' (Listings 4.1-4.4) and the dynamic
// schedule can account remeshed volume and build transfer maps.
#include <remesh/log.hpp>
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace remesh {

struct SizeLimits;    // size/size_limits.hpp
struct SurfaceBound;  // ops/surface_bound.hpp

/// Kinds of local operations, for statistics (Tables 5.8-5.10).
enum class OpKind : int {
    edge_removal = 0,      ///< interior edge removal incl. 3-2 and 4-4 flips (§3.1.1)
    boundary_edge_removal, ///< flat boundary edge removal, creates 2m-2 tets
    face_removal,          ///< 2-3 flip (single face removal)
    multi_face_removal,    ///< m-face removal, m >= 2 (§3.1.2)
    flip_22,               ///< 2-2 flip on a flat boundary
    smoothing,             ///< optimization-based vertex smoothing (§3.2)
    contraction,           ///< edge contraction (§3.3)
    insertion,             ///< vertex insertion (§3.4)
    count
};
const char* op_kind_name(OpKind k);

/// Attempt/success counters and time for one kind of operation.
struct OpCounter {
    long attempts = 0;
    long successes = 0;
    double seconds = 0.0;
};

/// Counters for every kind of operation plus notable events.
struct OpStatistics {
    std::array<OpCounter, static_cast<int>(OpKind::count)> ops{};
    long ring_limit_hits = 0;  ///< edges skipped because their ring exceeded the limit
    OpCounter& operator[](OpKind k) { return ops[static_cast<int>(k)]; }
    const OpCounter& operator[](OpKind k) const { return ops[static_cast<int>(k)]; }
    OpStatistics& operator+=(const OpStatistics& o);
};

/// What an operation did. Handles in `removed` are dead after a successful
/// operation (their slots may already be reused by `created`).
struct OpOutcome {
    bool changed = false;
    std::vector<TetId> removed;
    std::vector<TetId> created;
};

/// Everything an operation needs besides the mesh.
struct OpContext {
    QualityOptions quality{};
    /// Threads of the passes' speculative rounds and whole-mesh work
    /// (ParallelOptions::threads; 0 = OpenMP's default). Never changes a result.
    int threads = 0;
    /// If true (default), an operation is performed only if the worst new tet
    /// is better than the worst deleted tet. Size control may switch this off;
    /// the validity check (no inverted or degenerate tet) is never switched off.
    bool require_improvement = true;
    /// Extra invariant checked on the created tets after applying an operation
    /// (edge-length limits, frozen regions, ...). Returning false rolls back.
    std::function<bool(const TetMesh&, const std::vector<TetId>& created)> accept;
    /// Edge-length limits of size control (§6.2), or null (off). Every
    /// operation consults them before committing and rolls back when an edge
    /// it creates or changes violates them; the exact rule (created edges in
    /// [s·ℓ, l·ℓ], changed edges never further out of range, untouched edges
    /// ignored) is documented in size/size_limits.hpp. Not owned.
    const SizeLimits* size_limits = nullptr;
    OpStatistics* stats = nullptr;  ///< may be null
    const Logger* logger = nullptr; ///< may be null
    /// Radians. Boundary edge removal and 2-2 boundary flips act on exactly
    /// flat boundary edges (the domain is kept), and, if > 0, also on edges
    /// whose two boundary faces fold by at most this angle: the surface then
    /// moves by the tets between the old and the new faces. Only for boundary
    /// modes that let the surface move (the dynamic mesher's quadric mode).
    double boundary_fold_angle = 0.0;
    /// Spire guard (§2.1 "spires"; the dynamic mesher's
    /// DynamicOptions::min_volume_length): if > 0, no operation leaves a tet
    /// it creates or reshapes with a volume-length measure below
    /// min(this, the worst volume-length among the tets it replaces or
    /// reshapes). 0: off.
    double min_volume_length = 0.0;
    /// The hausdorff boundary mode's reference surface and bound, or null
    /// (off): every operation that changes boundary faces keeps the surface
    /// within the bound of the reference both ways (ops/surface_bound.hpp).
    /// Not owned.
    const SurfaceBound* surface_bound = nullptr;
    /// The run's deadline or cancellation, or null: true = stop now. The
    /// passes poll it between operations (every kStopPollInterval
    /// candidates, and at each speculative round) and then return early with
    /// the mesh valid; the operations themselves never call it.
    std::function<bool()> stop;
};

/// Candidates between two polls of OpContext::stop: a clock read per 64
/// operations costs nothing next to them, and 64 operations take
/// milliseconds, so a pass ends promptly after the deadline.
constexpr long kStopPollInterval = 64;

/// OpContext::stop, polled every kStopPollInterval-th candidate `i`.
inline bool stop_requested(const OpContext& ctx, long i) {
    return i % kStopPollInterval == 0 && ctx.stop && ctx.stop();
}

/// Quality of tet t under ctx.quality.
double tet_quality(const TetMesh& mesh, TetId t, const QualityOptions& q);
/// Quality of a candidate tet given by vertex ids (need not exist).
double tet_quality(const TetMesh& mesh, const TetVertices& v, const QualityOptions& q);
/// Worst quality among the alive tets of a set (+inf if none).
double worst_quality(const TetMesh& mesh, const std::vector<TetId>& tets, const QualityOptions& q);
/// TetMesh::replace_tets, refusing instead of throwing: false (mesh
/// unchanged, a debug message logged) when the new tets cannot be glued in —
/// a new face that already exists outside the cavity, which valid geometry
/// never produces but a mesh whose surface a motion folded onto itself can.
bool try_replace_tets(TetMesh& mesh, const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                      std::vector<TetId>& created, const OpContext& ctx);
/// The spire guard's reference for an operation on `before` (alive tets,
/// evaluated before the operation): min(ctx.min_volume_length, their worst
/// volume-length measure), or -inf when the guard is off.
double spire_reference(const TetMesh& mesh, const std::vector<TetId>& before, const OpContext& ctx);
/// True if every alive tet of `after` has a volume-length measure of at
/// least `reference` (spire_reference of the operation's tets).
bool spire_guard_holds(const TetMesh& mesh, const std::vector<TetId>& after, double reference, const OpContext& ctx);
/// Exact positive orientation of a candidate tet.
bool positively_oriented(const TetMesh& mesh, const TetVertices& v);

}  // namespace remesh

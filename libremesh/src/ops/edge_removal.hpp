#pragma once
// Edge removal (reference §3.1.1, Figure 3.3): delete the m tets around an
// edge ab and fill their union with the tets conv(a ∪ t), conv(b ∪ t) for the
// triangles t of a triangulation T of the ring (link) R of ab. T is the one
// that maximizes the worst new tet, found with Klincsek's O(m³) dynamic
// program. An interior edge gives 2m-4 tets (3-2 flip for m = 3, 4-4 flip for
// m = 4). A boundary edge can be removed only when its two boundary faces are
// exactly coplanar, carry the same marker, and the tets subtend exactly 180°
// around it; then the ring is an open polygon r_0..r_m closed by the chord
// r_0 r_m, and the removal gives 2m-2 tets (a 2-2 flip for m = 2).
//
// Also holds the small helpers shared by the topological operations
// (face_removal.cpp, topological_pass.cpp): ring walking from a known tet,
// the checkpointed apply step and the per-kind timer.
#include "ops/operation.hpp"

#include <array>
#include <chrono>
#include <limits>
#include <vector>

namespace remesh {

/// Which edges remove_edge may remove.
struct EdgeRemovalOptions {
    /// Edges with more tets around them are skipped (OpStatistics::ring_limit_hits).
    int max_ring = 20;
    bool interior = true;  ///< interior edges (2m-4 tets)
    bool boundary = true;  ///< flat boundary edges (2m-2 tets)
};

/// Result of the Klincsek dynamic program.
struct RingTriangulation {
    /// Worst quality of the new tets; -infinity if no triangulation has all
    /// new tets positively oriented and better than the threshold.
    double quality = -std::numeric_limits<double>::infinity();
    /// Triangles (i, j, k), i < j < k, indices into the ring. Triangle (i,j,k)
    /// creates the tets (r_i, r_j, r_k, b) and (r_i, r_k, r_j, a).
    std::vector<std::array<int, 3>> triangles;
    bool valid() const { return quality > -std::numeric_limits<double>::infinity(); }
};

/// Klincsek's DP (§3.1.1) over the polygon ring[0..n-1], closed by the edge
/// (n-1, 0): a triangulation maximizing the worst quality of the tets
/// conv(a ∪ t), conv(b ∪ t). The ring is ordered as in EdgeRing, i.e.
/// orient3d(a, b, ring[i], ring[i+1]) > 0 around the removed edge.
/// Every new tet is checked with exact orient3d; a triangle whose tets are not
/// both positive, or not both of quality > threshold, is never used.
/// Cost O(n³) time, O(n²) memory.
/// If `chord_allowed` is given (n×n, row-major), a chord (i, j), j − i >= 2,
/// with chord_allowed[i*n + j] == 0 is never used (size limits, §6.2); the
/// closing edge (0, n−1) is not filtered here.
RingTriangulation optimal_ring_triangulation(const std::vector<Vec3>& ring, const Vec3& a, const Vec3& b,
                                             const QualityOptions& q,
                                             double threshold = -std::numeric_limits<double>::infinity(),
                                             const std::vector<char>* chord_allowed = nullptr);

/// Attempts to remove edge (a, b) of tet t (§3.1.1; no-op if t lacks a or b). Counts an attempt for an
/// interior edge or a flat boundary edge (OpKind::edge_removal /
/// boundary_edge_removal). Performs the optimal removal if every new tet is
/// positively oriented and (ctx.require_improvement) the worst new tet beats
/// the worst old one, and ctx.accept agrees; otherwise the mesh is unchanged.
OpOutcome remove_edge(TetMesh& mesh, TetId t, VertexId a, VertexId b, const OpContext& ctx,
                      const EdgeRemovalOptions& opt = {});
/// As above, locating a tet of the edge first (no-op if (a, b) is not an edge).
OpOutcome remove_edge(TetMesh& mesh, VertexId a, VertexId b, const OpContext& ctx,
                      const EdgeRemovalOptions& opt = {});

namespace detail {

/// Ordered ring around edge (a, b) of tet t (same conventions as
/// TetMesh::edge_ring, but starting from a known tet: O(m)).
void ring_from_tet(const TetMesh& mesh, TetId t, VertexId a, VertexId b, EdgeRing& out);

/// True if `ring` is a boundary edge whose two boundary faces are exactly
/// coplanar, have equal markers, and lie on opposite sides of the edge (the
/// tets subtend exactly 180°), so that removing it keeps the domain; or, with
/// fold_angle > 0 (radians, OpContext::boundary_fold_angle), whose faces have
/// equal markers and fold by at most fold_angle (the domain changes).
bool flat_boundary_ring(const TetMesh& mesh, const EdgeRing& ring, double fold_angle = 0.0);

/// flat_boundary_ring with the context's fold angle; under a surface bound
/// (the hausdorff mode) a folded edge must also have an end on no feature
/// edge (a facet vertex of the feature classification): every feature edge
/// and marker border has two non-facet ends, so no feature is flipped away.
bool boundary_ring_flippable(const TetMesh& mesh, const EdgeRing& ring, const OpContext& ctx);

/// Edge removal on an already validated ring (interior, or flat boundary),
/// counted and timed as `kind`.
OpOutcome remove_edge_ring(TetMesh& mesh, const EdgeRing& ring, const OpContext& ctx, OpKind kind);

/// Replaces old_tets by new_tets inside a checkpoint; rolls back if ctx.accept
/// rejects the result, else commits. Refuses (mesh untouched) if a created
/// edge violates ctx.size_limits. Fills `out` and returns out.changed.
bool apply_replacement(TetMesh& mesh, const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                       const OpContext& ctx, OpOutcome& out);

/// True if all tets carry the same region label: an operation never mixes
/// regions (replace_tets gives the new tets the label of the first old one).
bool same_label(const TetMesh& mesh, const std::vector<TetId>& tets);

/// Counts an attempt of `kind` in ctx.stats and adds the elapsed time when
/// destroyed, plus a success if success() was called.
class OpTimer {
public:
    OpTimer(const OpContext& ctx, OpKind kind) : m_stats(ctx.stats), m_kind(kind), m_success_kind(kind) {
        if (m_stats) {
            ++(*m_stats)[kind].attempts;
            m_start = std::chrono::steady_clock::now();
        }
    }
    ~OpTimer() {
        if (!m_stats) return;
        const std::chrono::duration<double> dt = std::chrono::steady_clock::now() - m_start;
        (*m_stats)[m_kind].seconds += dt.count();
        if (m_success) ++(*m_stats)[m_success_kind].successes;
    }
    OpTimer(const OpTimer&) = delete;
    OpTimer& operator=(const OpTimer&) = delete;
    void success() { success(m_kind); }
    /// Counts the success under another kind (e.g. an attempt that could have
    /// been a multi-face removal but ended as a 2-3 flip).
    void success(OpKind performed) {
        m_success = true;
        m_success_kind = performed;
    }

private:
    OpStatistics* m_stats;
    OpKind m_kind;
    OpKind m_success_kind;
    bool m_success = false;
    std::chrono::steady_clock::time_point m_start{};
};

}  // namespace detail
}  // namespace remesh

#pragma once
// Size limits on local operations (reference §6.2), internal header.
//
// THE RULE. An edge ab has the normalized length ρ = |b − a| / ℓ(midpoint)
// (SizeField, evaluated at the current positions). Coefficients s ≤ 1 ≤ l.
// For an operation let N be the edges of the tets it deletes or reshapes
// (before the operation, including edges that survive it) and
//     lo = min(s, min_N ρ),   hi = max(l, max_N ρ).
// The operation is accepted only if
//   (a) every edge it CREATES ends with lo ≤ ρ ≤ hi;
//   (b) every existing edge whose length it CHANGES (an endpoint moved:
//       smoothing, the survivor of a contraction) ends with
//           min(s, ρ_old) ≤ ρ_new ≤ max(l, ρ_old)
//       — an edge in range stays in range, an out-of-range edge may move
//       toward (or into) the range but never further out;
//   (c) a contraction (it removes a vertex: it coarsens) of an edge that is
//       not too short (ρ ≥ s) creates edges within [s, l] itself, not
//       within [lo, hi].
// Consequences:
//   * where the mesh is within [s, l] (after the size-control phase, or a
//     mesh that starts with good sizes) this is exactly §6.2: no created or
//     changed edge may leave [s·ℓ, l·ℓ];
//   * where a simulation has already pushed the mesh out of range, an
//     operation is never blocked by edges it does not touch, and it may
//     replace out-of-range edges by new ones no more extreme than what is
//     already there where it acts (a crushed region can still be flipped);
//   * composed over any run, the mesh's extremes never grow:
//     min ρ ≥ min(s, min ρ_0), max ρ ≤ max(l, max ρ_0) (ρ_0: the input).
// Deleted and untouched edges are free. Where ℓ is not finite and positive
// (a user callback) an edge is neither limited nor widens the bounds.
// shortest = 0 disables the lower bound, longest = +inf the upper one (the
// size-control phase uses one-sided limits, Listings 6.1-6.2).
//
// Where the operations apply it (before committing, or rolling back):
//   edge removal / 2-2 flips: N = the tets around ab; out-of-bounds chords
//   are pruned inside Klincsek's DP, so the best valid triangulation is
//   chosen; face removal (2-3, multi-face): N = the removed tets, the new
//   edge ab is checked; smoothing: rule (b) on the edges at v (the step is
//   halved back toward the start until they pass); contraction: N = both
//   stars, the edges at the survivor after its smoothing by (a)/(c) if new,
//   (b) if they existed; insertion: N = the cavity, the coned edges are
//   checked before cavity improvement and every edge at the new vertex
//   again after it (the flips and smoothing of cavity improvement are
//   checked one by one).
#include <remesh/size_field.hpp>
#include <remesh/tensor_field.hpp>
#include <remesh/tet_mesh.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace remesh {

struct SizeLimits {
    SizeField field;          ///< ℓ(x); must not be empty
    /// Anisotropy (§7.1): lengths are measured in isotropic space,
    /// |E(midpoint)(b − a)|, against the isotropic-space ℓ. Empty: physical.
    TensorField tensor;
    double shortest = 0.5;    ///< s (0: no lower bound)
    double longest = 1.5;     ///< l (+inf: no upper bound)
    /// Operations rejected by the limits (diagnostics; relaxed atomic so that
    /// a const SizeLimits can be shared).
    mutable std::atomic<long> rejections{0};

    SizeLimits() = default;
    SizeLimits(SizeField f, double s, double l, TensorField e = {})
        : field(std::move(f)), tensor(std::move(e)), shortest(s), longest(l) {}
    SizeLimits(const SizeLimits& o) : field(o.field), tensor(o.tensor), shortest(o.shortest), longest(o.longest) {}
    SizeLimits& operator=(const SizeLimits& o) {
        field = o.field;
        tensor = o.tensor;
        shortest = o.shortest;
        longest = o.longest;
        return *this;
    }

    /// ρ of segment ab; NaN where ℓ is not finite and positive.
    double ratio(const Vec3& a, const Vec3& b) const {
        const double ideal = field.at_edge(a, b);
        if (!(std::isfinite(ideal) && ideal > 0)) return std::numeric_limits<double>::quiet_NaN();
        return tensor_length(tensor, a, b) / ideal;
    }
    bool in_range(double rho) const { return std::isnan(rho) || (rho >= shortest && rho <= longest); }
    /// A new edge ab, judged against [s, l] alone (no neighbourhood).
    bool created_ok(const Vec3& a, const Vec3& b) const { return in_range(ratio(a, b)); }
    /// An existing edge moved from (a0, b0) to (a1, b1): its new ratio must
    /// lie in [min(s, ρ_old), max(l, ρ_old)].
    bool changed_ok(const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1) const {
        if (a0 == a1 && b0 == b1) return true;
        const double r1 = ratio(a1, b1);
        if (std::isnan(r1) || (r1 >= shortest && r1 <= longest)) return true;
        const double r0 = ratio(a0, b0);
        return std::isnan(r0) || (r1 >= std::min(shortest, r0) && r1 <= std::max(longest, r0));
    }
    void count_rejection() const { rejections.fetch_add(1, std::memory_order_relaxed); }
    /// Widens [lo, hi] to include rho (NaN: unchanged).
    static void widen_to(double rho, double& lo, double& hi) {
        if (std::isnan(rho)) return;
        lo = std::min(lo, rho);
        hi = std::max(hi, rho);
    }
    void widen(double rho, double& lo, double& hi) const { widen_to(rho, lo, hi); }
    static bool within(double rho, double lo, double hi) { return std::isnan(rho) || (rho >= lo && rho <= hi); }
};

/// The bounds [lo, hi] of the rule: [s, l] widened by the ratios of every
/// edge of `tets` (N), at the current positions.
struct SizeBounds {
    double lo = 0.0, hi = 0.0;
    bool within(double rho) const { return SizeLimits::within(rho, lo, hi); }
};
SizeBounds neighbourhood_bounds(const TetMesh& mesh, const SizeLimits& limits, const std::vector<TetId>& tets);

/// Replacing old_tets by new_tets (no vertex moves): every edge of new_tets
/// that is not an edge of old_tets is created and must be within the bounds
/// of old_tets.
bool replacement_within_limits(const TetMesh& mesh, const SizeLimits& limits, const std::vector<TetId>& old_tets,
                               const std::vector<TetVertices>& new_tets);

/// Every edge at `v` (current positions) within `bounds` (a new vertex).
bool vertex_edges_within(const TetMesh& mesh, const SizeLimits& limits, VertexId v, const SizeBounds& bounds);

/// Moving v from its current position to x: each edge to `neighbors`
/// changes and must pass changed_ok.
bool move_within_limits(const TetMesh& mesh, const SizeLimits& limits, VertexId v, const Vec3& x,
                        const std::vector<VertexId>& neighbors);

/// The edges at a vertex before an operation that changes them (contraction).
struct VertexEdgeSnapshot {
    VertexId v = kNone;
    Vec3 position = Vec3::Zero();
    std::vector<std::pair<VertexId, Vec3>> neighbors;  ///< sorted by id
    void take(const TetMesh& mesh, VertexId v);
};

/// Every edge at `v` now: an edge to a former neighbour (in `before`) is
/// changed (changed_ok), any other is created (within `bounds`). Neighbours
/// other than v are assumed not to have moved.
bool vertex_edges_within_limits(const TetMesh& mesh, const SizeLimits& limits, VertexId v,
                                const VertexEdgeSnapshot& before, const SizeBounds& bounds);

/// Every edge of the alive tets once, as (smaller id, larger id), ascending.
void unique_edges(const TetMesh& mesh, std::vector<std::pair<VertexId, VertexId>>& edges);

}  // namespace remesh

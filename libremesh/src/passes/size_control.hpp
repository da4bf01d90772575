#pragma once
// The size-control phase (reference §6.3, Listings 6.1-6.3), internal header.
//
// SizeControl(M, ℓ, s, l):
//   0. nothing to do if every edge has s ≤ ρ ≤ l (ρ = length / ℓ(midpoint));
//   1. a global smoothing pass and a global topological pass (hill climbing,
//      no size limits: they only even out the vertex distribution);
//   2. rounds of
//      a. EdgeContractSize on every edge with ρ < s, shortest first:
//         quality-insensitive contraction of the edge (either direction),
//         else of an edge (a, x) or (b, x) of its tets that removes a or b,
//         shortest first; a contraction must not create or lengthen an edge
//         beyond l (one-sided limits [0, l]: Listing 6.1);
//      b. VertexInsertSize on every edge with ρ > l, longest first:
//         quality-insensitive insertion at the midpoint (split_edge) with a
//         cavity that deletes no vertex, then the usual (hill-climbing) cavity
//         improvement; no edge at the new vertex, nor any the cavity
//         improvement creates or changes, may end below s (limits [s, ∞]:
//         Listing 6.2);
//      c. if neither the largest nor the smallest ρ improved: a global
//         smoothing pass and a global topological pass, now under the full
//         limits [s, l] (so they cannot undo the phase's work);
//      until every edge is in range, the number of out-of-range edges has not
//      decreased for `max_stalled_rounds` rounds, `max_rounds` is reached or
//      `stop()` says so;
//   3. equalization (see SizeControlSettings::equalize_below).
// Every operation keeps every tet positively oriented (exact orient3d), so
// the mesh is valid after every pass; the domain is preserved by the usual
// boundary rules of contraction and insertion.
#include "ops/operation.hpp"
#include "passes/pass_settings.hpp"
#include "size/size_limits.hpp"

#include <remesh/size_field.hpp>

#include <functional>
#include <string>

namespace remesh {

struct SizeControlSettings {
    /// The passes' options; passes.operations.contraction off: no coarsening
    /// (too-short edges stay), insertion off: no refinement (too-long edges stay).
    PassSettings passes{};
    /// Equalization (a deviation from Listing 6.3, measured in
    /// docs/performance.md): once the range holds, contract edges with
    /// ρ < equalize_below, shortest first, creating edges only within [s, l]
    /// and keeping the worst tet around the survivor at least
    /// min(its worst before, equalize_quality_floor). Meshes that just
    /// satisfy [s, l] have a median ρ near sqrt(s·l) (0.87 for 0.5, 1.5),
    /// i.e. ~1.5x too many tets; this moves the median toward 1.
    /// 0 = off.
    double equalize_below = 0.9;
    double equalize_quality_floor = 0.3;
    int max_rounds = 40;
    int max_stalled_rounds = 3;
    /// Checked between operations' batches; true = stop now (time limit, cancel).
    std::function<bool()> stop;
    /// Called after every pass with its name ("size smoothing", "size
    /// topological", "size contraction", "size insertion") and its successes.
    std::function<void(const std::string& pass, long successes)> after_pass;
};

struct SizeControlResult {
    bool ran = false;       ///< false if every edge was already in range
    int rounds = 0;
    long contractions = 0;  ///< successful EdgeContractSize calls
    long insertions = 0;    ///< successful VertexInsertSize calls
    long contraction_failures = 0, insertion_failures = 0;
    long equalized = 0;     ///< contractions of the equalization step
    std::string stop_reason;
};

/// Runs the phase with the limits' field and coefficients. `base` supplies the
/// quality measure, statistics and logger (its require_improvement and
/// size_limits are overridden per step as described above).
SizeControlResult run_size_control(TetMesh& mesh, const SizeLimits& limits, const SizeControlSettings& settings,
                                   const OpContext& base);

/// EdgeContractSize (Listing 6.1) for edge (a, b); true if the edge is gone.
bool edge_contract_size(TetMesh& mesh, VertexId a, VertexId b, const ContractionOptions& opt, const OpContext& ctx);

}  // namespace remesh

#pragma once
// Edge contraction (reference §3.3); the pass over a tet set is passes/contraction_pass.hpp.
#include "ops/operation.hpp"
#include "ops/smoothing.hpp"

#include <vector>

namespace remesh {

struct ContractionOptions {
    SmoothingOptions smoothing{};  ///< smoothing of the merged vertex; its boundary mode also sets the boundary rules
    bool smooth_merged_vertex = true;
    /// Quality-insensitive contraction (ctx.require_improvement == false) is
    /// accepted only if the worst tet around the survivor afterwards is at
    /// least min(its worst before, this floor) (0: only positive quality).
    double insensitive_floor = 0.0;
};

/// Contracts edge (a,b) onto a or b (§3.3): the surviving vertex stays at its
/// own position, then is smoothed; accepted only if the worst tet incident to
/// it afterwards beats the worst tet incident to a or b before (when
/// ctx.require_improvement). Boundary rules: a boundary endpoint is the
/// survivor; two boundary endpoints only along a boundary edge of one flat
/// facet or one straight segment (never in quadric mode); corners and fixed
/// vertices are never removed. The link condition keeps the mesh manifold.
/// On failure the mesh is unchanged.
/// With ctx.require_improvement == false (size control, Listing 6.1) the
/// quality test is replaced by "every new tet has positive quality"; the exact
/// orientation test always applies. ctx.size_limits, if set, is checked on
/// every edge at the survivor after its smoothing (size/size_limits.hpp).
OpOutcome contract_edge(TetMesh& mesh, VertexId a, VertexId b, const ContractionOptions& opt, const OpContext& ctx);

/// As contract_edge, but only removing `remove` into `keep` (no-op if that
/// direction breaks the boundary rules). Counted as a contraction attempt.
OpOutcome contract_edge_onto(TetMesh& mesh, VertexId keep, VertexId remove, const ContractionOptions& opt,
                             const OpContext& ctx);

}  // namespace remesh

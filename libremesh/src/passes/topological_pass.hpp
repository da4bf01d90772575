#pragma once
// TopologicalPass (reference §4.2.2, Listing 4.2): edge removal on every edge
// of the tets of K that still exists, then face removal on every face of the
// tets of K that still exists.
#include "ops/operation.hpp"

#include <vector>

namespace remesh {

class SpeculativeRounds;  // ops/speculative_rounds.hpp

/// Enable flags of the pass (§4.2.2, and the ablations of Table 5.12).
struct TopologicalPassOptions {
    bool edge_removal = true;           ///< interior edge removal (3-2, 4-4, ...)
    bool boundary_edge_removal = true;  ///< flat boundary edge removal (2m-2 tets)
    bool face_removal = true;           ///< 2-3 flips (and multi-face removal if enabled)
    bool multi_face_removal = true;     ///< m-face removal, m >= 2
    bool flip_22 = true;                ///< 2-2 flips on a flat boundary
    int max_ring = 20;                  ///< edge removal ring size limit
    int max_sandwiched_faces = 64;      ///< search limit of multi-face removal
};

/// Runs the pass over the tets K (dead handles in K are ignored) and returns
/// K': the surviving tets of K plus every tet the pass created that is still
/// alive, sorted by handle. Attempts, successes and seconds per OpKind go to
/// ctx.stats (if set). Every operation follows the acceptance rules of
/// operation.hpp, so the mesh stays valid and its domain unchanged.
/// With `spec`, a phase over at least kSpeculativeMinCandidates edges (faces)
/// runs in speculative rounds on ctx.threads threads
/// (speculative_rounds.hpp): same result for every thread count.
std::vector<TetId> topological_pass(TetMesh& mesh, const std::vector<TetId>& K, const OpContext& ctx,
                                    const TopologicalPassOptions& opt = {}, SpeculativeRounds* spec = nullptr);

}  // namespace remesh

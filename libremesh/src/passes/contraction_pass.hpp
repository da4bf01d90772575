#pragma once
// EdgeContractPass (reference Listing 4.3): contraction attempted on every
// edge of a tet set.
#include "ops/edge_contraction.hpp"

#include <vector>

namespace remesh {

class SpeculativeRounds;  // passes/speculative_rounds.hpp

/// EdgeContractPass (Listing 4.3): attempts each distinct edge of K once;
/// returns K' (surviving tets of K plus every created or changed tet).
/// With `spec` and at least kSpeculativeMinCandidates edges, the edges are
/// attempted in speculative rounds on ctx.threads threads
/// (speculative_rounds.hpp): same result for every thread count.
std::vector<TetId> edge_contraction_pass(TetMesh& mesh, const std::vector<TetId>& K, const ContractionOptions& opt,
                                         const OpContext& ctx, SpeculativeRounds* spec = nullptr);

}  // namespace remesh

#pragma once
// Checks shared by the tests of the deterministic parallel code (speculative
// rounds, src/ops/speculative_rounds.hpp): runs at 1, 2 and 3 threads that
// must give bit-identical meshes and identical operation counts.
#include "ops/operation.hpp"
#include "passes/speculative_rounds.hpp"

#include <remesh/tet_mesh.hpp>

#include <functional>
#include <vector>

namespace remesh::test {

inline constexpr int kThreadCounts[] = {1, 2, 3};

/// A jittered Kuhn cube (n = 14: 3,375 vertices, 16,464 tets), classified:
/// enough candidates for every pass to use the rounds.
TetMesh classified_jittered_cube(int n, unsigned seed);
/// The worst tet quality (default QualityOptions).
double worst(const TetMesh& m);
/// The worst `fraction` of the tets, ascending handle.
std::vector<TetId> worst_tets(const TetMesh& m, double fraction);

using Pass = std::function<std::vector<TetId>(TetMesh&, const OpContext&, SpeculativeRounds&)>;
/// Runs `pass` on a copy of `start` at each thread count; checks validity,
/// monotone worst quality and synced copies; compares with the 1-thread run.
void check_deterministic(const TetMesh& start, const Pass& pass, bool expect_change = true);

}  // namespace remesh::test

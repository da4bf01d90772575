#pragma once
// Seeded renumbering of a mesh (ImproveOptions::seed), internal header.
//
// The passes try their candidates in handle order (vertices ascending,
// edges and faces by vertex ids, tets by quality then handle), so the
// numbering decides which of many equally valid hill-climbing paths the
// schedule takes. Renumbering by a seeded permutation gives a different,
// still deterministic, path — a restart. The permutation comes from
// splitmix64 and a Fisher-Yates shuffle written out here, so that a seed
// means the same mesh with every standard library.
#include <remesh/tet_mesh.hpp>

#include <cstdint>

namespace remesh {

/// A copy of `mesh` with its vertices and tets renumbered by a permutation
/// drawn from `seed`, each tet's vertices evenly permuted (orientation
/// kept), vertex data (kinds, quadrics, homes, fixed flags), tet labels and
/// boundary face markers carried along. Geometry and connectivity are the
/// same up to the numbering.
TetMesh seeded_renumbering(const TetMesh& mesh, std::uint64_t seed, int threads);

}  // namespace remesh

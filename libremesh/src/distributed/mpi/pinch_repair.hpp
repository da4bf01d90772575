#pragma once
// Parts that pinch along an edge (internal header). A partition may give a
// part tets around an edge in two or more arcs that share no face there
// (the part touches itself along the edge). No TetMesh holds such a part
// (its edge would lie on four boundary faces), and unlike a pinched vertex
// (improve_part splits those) an edge cannot be split without cutting the
// part. So the arcs other than the largest leave: their tets go to the rank
// across most of their interface faces, and the check repeats, since a
// moved arc may pinch its new part.
#include "distributed/mpi/comm.hpp"

#include <remesh/mesh_part.hpp>

#include <cstdint>
#include <vector>

namespace remesh::mpi {

/// The tets of every arc but the largest (ties: the one with the lowest
/// tet) of each edge of `mesh` whose tets form several arcs, by arc.
std::vector<std::vector<std::size_t>> edge_pinched_arcs(const MeshData& mesh);

/// Collective. Moves tets until no part pinches along an edge (at most
/// `passes` migrations). Returns the tets moved (global); adds the bytes
/// sent to *bytes. @throws DistributedError if pinches remain.
/// `tags` (per point, or null) travel as in migrate_tagged.
long repair_edge_pinches(const Comm& c, MeshPart& part, int passes, double* bytes, std::vector<std::uint8_t>* tags);

}  // namespace remesh::mpi

#pragma once
// Migration with a per-vertex tag (internal header): the driver marks the
// vertices of the interfaces it just froze, so that after the move each
// rank knows where the next round's work is (band_improve.hpp).
#include "distributed/mpi/comm.hpp"

#include <remesh/mesh_part.hpp>

#include <cstdint>
#include <vector>

namespace remesh::mpi {

/// migrate (distributed.hpp); `tags` (per point, or null) travel with the
/// vertices and come back per point of the new part.
double migrate_tagged(const Comm& c, MeshPart& part, const std::vector<int>& destination,
                      std::vector<std::uint8_t>* tags);

}  // namespace remesh::mpi

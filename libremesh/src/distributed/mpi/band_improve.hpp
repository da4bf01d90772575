#pragma once
// The rounds after the first (internal header). Round 1 improved every part
// away from its frozen interfaces; what it could not touch lies in a band
// around those interfaces, which the repartition put inside the new parts.
// So a later round improves only a sub-mesh of each part: the tets within
// a few vertex rings of the old interface vertices (tagged through the
// migration), with the sub-mesh's cut faces frozen like interfaces — the
// same improve_part — and stitches the result back. Its cost follows the
// interfaces' size, not the part's.
#include <remesh/improve.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_part.hpp>

#include <cstdint>
#include <vector>

namespace remesh::mpi {

/// The tets within `rings` vertex rings of the seed vertices (ring 1: the
/// tets at a seed).
std::vector<std::uint8_t> tets_near(const MeshData& mesh, std::vector<std::uint8_t> seeds, int rings);

/// Improves the tets within `rings` rings of the tagged vertices (none:
/// nothing to do) and puts them back into the part. New vertices get
/// kNoGlobalId; the part's interface list is stale afterwards (the driver
/// finds it anew). Returns the tets of the sub-mesh.
long improve_band(MeshPart& part, const std::vector<std::uint8_t>& tags, int rings, const ImproveOptions& options,
                  const Logger& log);

}  // namespace remesh::mpi

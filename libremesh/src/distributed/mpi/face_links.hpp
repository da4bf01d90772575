#pragma once
// The faces of the distributed mesh, linked across ranks (internal header).
// Each tet face is keyed by its three global vertex ids; faces no local tet
// shares go to the key's home rank (comm.hpp: home_rank), which pairs them
// and tells both sides who is across. A face nobody pairs is on the global
// boundary; a key seen three times is a non-conforming mesh.
#include "distributed/mpi/comm.hpp"

#include <remesh/mesh_part.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace remesh::mpi {

struct FaceLinks {
    long long tet_offset = 0;            ///< global index of this rank's first tet
    std::vector<long long> neighbor;     ///< per face slot 4t+f: global index of the tet across, -1 = boundary
    std::vector<int> neighbor_rank;      ///< ... and its rank (-1 = boundary)
    std::vector<std::uint8_t> neighbor_flag;  ///< ... and the flag that tet's rank gave it
};

/// Collective. `flags` (per local tet, or empty = 0) travel to the other
/// side of each face. Problems (a face in three tets) go to *problem.
FaceLinks link_faces(const Comm& c, const MeshPart& part, const std::vector<std::uint8_t>& flags, double* bytes,
                     std::string* problem);

/// The interface faces of part (faces linked to another rank), in slot order.
void store_interfaces(const Comm& c, MeshPart& part, const FaceLinks& links);

}  // namespace remesh::mpi

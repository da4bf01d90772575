#pragma once
// Transfer maps of a step (ch. 8-9; Wicke et al. 2010): per-tet volume-overlap
// weights and per-vertex barycentric weights from the numbering at the start
// of the step to the new one. Only the remeshed region is computed; the rest
// maps 1:1.
#include "dynamic/remeshed_region.hpp"

#include <remesh/dynamic.hpp>
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

/// Handle ↔ compact index of one numbering (a MeshData made by to_data).
struct Numbering {
    std::vector<std::int32_t> tet_index;     ///< handle → compact index, -1 if dead
    std::vector<std::int32_t> vertex_index;  ///< handle → compact index, -1 if dead
    int tets = 0, vertices = 0;
    static Numbering of(const TetMesh& mesh);  ///< the numbering to_data() produces
};

/// Fills `maps` (old = numbering at the step's start, new = numbering now).
void build_transfer_maps(const TetMesh& mesh, const RemeshedRegion& region, const Numbering& old_numbering,
                         const Numbering& new_numbering, TransferMaps& maps);

/// Identity maps for a step that changed nothing.
TransferMaps identity_transfer(int tets, int vertices);

/// The map of `first` followed by `second` (second's old numbering must be
/// first's new one): the maps of a step taken in sub-steps.
/// @throws std::logic_error if the numberings do not chain.
TransferMaps compose_transfer_maps(const TransferMaps& first, const TransferMaps& second);

}  // namespace remesh

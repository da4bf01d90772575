#pragma once
// Parts that pinch (internal header). A part of a partitioned mesh may touch
// itself at a vertex: the vertex's tets in the part form several fans that
// share no face there. A TetMesh refuses such a vertex (non-manifold), so
// the part's mesh gets one copy of the vertex per fan. A pinched vertex is
// always on the part's interface (its star in the global mesh is whole), so
// it is frozen and the copies never move apart; they are one vertex again
// when the part goes back to global ids.
#include <remesh/mesh_data.hpp>

#include <vector>

namespace remesh {

struct UnpinchedMesh {
    MeshData mesh;                  ///< the part's mesh, a pinched vertex split per fan (copies appended)
    std::vector<VertexId> original; ///< per vertex of `mesh`: the part's vertex it copies (itself if not a copy)
};

/// Splits every pinched vertex of `part` (faces follow the tets they bound;
/// a face whose tet is not in the part keeps its vertices). By value: a
/// caller that moves its mesh in holds one copy of it, not two, unless the
/// part pinches.
UnpinchedMesh unpinch(MeshData part);

}  // namespace remesh

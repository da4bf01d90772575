#pragma once
// Link condition for edge contraction (internal header): contracting (a,b)
// keeps the mesh a manifold triangulation iff lk(a) ∩ lk(b) = lk(ab), with
// the boundary closed off by a virtual vertex joined to every boundary face.
#include <remesh/tet_mesh.hpp>

namespace remesh {

bool link_condition_holds(const TetMesh& mesh, VertexId a, VertexId b);

}  // namespace remesh

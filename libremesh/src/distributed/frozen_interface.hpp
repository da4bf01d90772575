#pragma once
// Freezing the faces a part shares with its neighbours (internal header).
//
// Inside the part's TetMesh an interface face is a boundary face. Each gets a
// marker of its own below every real marker: the operations that rewrite
// boundary faces (2-2 flips, boundary edge removal) only join two faces of
// one marker, so unique markers already stop them; boundary insertion splits
// a face whatever its marker, and the operation filter below rolls back any
// operation that leaves an interface-marked face with a vertex that is not
// fixed (the interface vertices are fixed, so smoothing and contraction
// leave them alone, and every vertex an insertion makes is free).
#include <remesh/tet_mesh.hpp>

#include "schedule/improve_hooks.hpp"

#include <array>
#include <vector>

namespace remesh {

struct FrozenInterface {
    int first_marker = -1;  ///< interface face k has marker first_marker - k
    int count = 0;
    bool is_interface(int marker) const { return marker <= first_marker; }
    int index(int marker) const { return first_marker - marker; }
};

/// The markers for `count` interface faces below every marker in `real`
/// (and below 0). @throws InvalidMeshError if they would not fit in an int.
FrozenInterface frozen_interface_markers(const std::vector<int>& real, int count);

/// The filter that keeps every interface face as it is (see above).
OperationFilter frozen_interface_filter(const FrozenInterface& frozen);

/// The vertex handles of every interface face, by index, found among the
/// mesh's boundary faces. @throws InvalidMeshError naming the first interface
/// face that is missing or found twice.
std::vector<std::array<VertexId, 3>> find_interface_faces(const TetMesh& mesh, const FrozenInterface& frozen);

}  // namespace remesh

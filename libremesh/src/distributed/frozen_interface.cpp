// Interface faces of a part kept frozen through its improvement.
#include "distributed/frozen_interface.hpp"

#include <remesh/error.hpp>

#include <algorithm>
#include <climits>
#include <string>

namespace remesh {

FrozenInterface frozen_interface_markers(const std::vector<int>& real, int count) {
    long long lowest = 0;
    for (int m : real) lowest = std::min<long long>(lowest, m);
    // Interface markers go below the lowest real one; INT_MIN stays unused.
    if (lowest - 1 - count <= static_cast<long long>(INT_MIN))
        throw InvalidMeshError("part: " + std::to_string(count) + " interface faces do not fit below face marker " +
                               std::to_string(lowest));
    return FrozenInterface{static_cast<int>(lowest - 1), count};
}

OperationFilter frozen_interface_filter(const FrozenInterface& frozen) {
    return [frozen](const TetMesh& m, const std::vector<TetId>& created) {
        for (TetId t : created)
            for (int f = 0; f < 4; ++f) {
                if (!m.is_boundary_face(t, f) || !frozen.is_interface(m.face_marker(t, f))) continue;
                for (VertexId v : m.face_vertices(t, f))
                    if (!m.vertex_data(v).fixed) return false;  // a new vertex on the interface
            }
        return true;
    };
}

std::vector<std::array<VertexId, 3>> find_interface_faces(const TetMesh& mesh, const FrozenInterface& frozen) {
    std::vector<std::array<VertexId, 3>> faces(static_cast<std::size_t>(frozen.count), {kNone, kNone, kNone});
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f) {
            if (!mesh.is_boundary_face(t, f) || !frozen.is_interface(mesh.face_marker(t, f))) continue;
            const int k = frozen.index(mesh.face_marker(t, f));
            if (k >= frozen.count || faces[static_cast<std::size_t>(k)][0] != kNone)
                throw InvalidMeshError("part: interface face " + std::to_string(k) + " found twice");
            faces[static_cast<std::size_t>(k)] = mesh.face_vertices(t, f);
        }
    }
    for (int k = 0; k < frozen.count; ++k)
        if (faces[static_cast<std::size_t>(k)][0] == kNone)
            throw InvalidMeshError("part: interface face " + std::to_string(k) + " is not a boundary face of the part");
    return faces;
}

}  // namespace remesh

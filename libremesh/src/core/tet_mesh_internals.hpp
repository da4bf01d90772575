#pragma once
// What only the library's parallel engine and dynamic mesher may do to a
// TetMesh (kept out of the public interface): copy a mesh's state into a
// per-thread copy, replay journalled changes onto it, protect frozen regions.
#include <remesh/tet_mesh.hpp>

namespace remesh {

class TetMeshInternals {
public:
    /// TetMesh::assign_state: dst becomes a copy of src's state (no journal).
    static void assign_state(TetMesh& dst, const TetMesh& src) { dst.assign_state(src); }
    /// TetMesh::assign_changes: dst goes from src's state at cp to src's current state.
    static void assign_changes(TetMesh& dst, const TetMesh& src, const Checkpoint& cp) { dst.assign_changes(src, cp); }
    /// Protection of fixed vertices (and of the tets between them),
    /// counted by TetMesh::protected_removals.
    static void set_protect_fixed(TetMesh& mesh, bool on, bool frozen_tets) { mesh.set_protect_fixed(on, frozen_tets); }
};

}  // namespace remesh

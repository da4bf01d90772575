#pragma once
// The part of a mesh a step changed (ch. 8): from the journal of the step,
// the tets that existed at its start and were replaced or reshaped ("old"),
// and the tets that exist now and were created or reshaped ("new"). Tets in
// neither set are kept: same vertices at the same positions.
#include <remesh/tet_mesh.hpp>

#include <unordered_map>
#include <vector>

namespace remesh {

struct RemeshedRegion {
    std::vector<TetVertices> old_tets;  ///< vertices at the step's start
    std::vector<TetId> old_handles;     ///< their handles at the step's start
    std::vector<TetId> new_tets;        ///< alive now, ascending
    /// Per new tet: 1 if a topological operation created it (its vertex set
    /// was not a tet before), 0 if it only had a vertex smoothed.
    std::vector<std::uint8_t> new_created;
    std::vector<VertexId> moved_vertices;  ///< alive now and new or moved, ascending
    std::unordered_map<VertexId, Vec3> old_positions;  ///< positions at the start of every vertex written since
    Vec3 old_point(const TetMesh& mesh, VertexId v) const {
        auto it = old_positions.find(v);
        return it == old_positions.end() ? mesh.point(v) : it->second;
    }
    bool empty() const { return old_tets.empty() && new_tets.empty(); }
};

/// Builds the region from the changes recorded since the step's checkpoint.
RemeshedRegion find_remeshed_region(const TetMesh& mesh, const JournalChanges& changes);

}  // namespace remesh

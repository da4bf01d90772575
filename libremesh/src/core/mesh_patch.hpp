#pragma once
// The net change of a journalled transaction, as element records that can be
// replayed on another mesh (internal header).
//
// Speculative rounds (src/ops/speculative_rounds.hpp, docs/parallel.md
// "Speculative rounds") test an operation on a mesh in the round-start state
// and, when its test succeeded and nothing it touched has changed since, commit
// it on the main mesh. Re-running the operation there repeats its whole search
// (for a contraction: both stars, the link condition, the smoothing of the
// merged vertex); replaying the records it wrote costs O(records). A patch is
// recorded on the test mesh before its rollback: for every tet slot and vertex
// written since the checkpoint, the record at the checkpoint and the record
// now. Applying it to a mesh whose written elements are still in their
// checkpoint state (matches()) writes the same records there, with one
// difference: elements the change created get the target mesh's handles
// (allocated in ascending order of the recorded handles, frees first), since
// the target's free lists may differ from the recording mesh's. Every handle
// inside the records (vertices of tets, adjacency codes, a vertex's incident
// tet) is translated accordingly, so the result is the recorded change up to
// that renaming, and a function of the target's state and the patch only.
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

class MeshPatch {
public:
    /// Records the net change of `mesh` since cp (open, normally the
    /// innermost checkpoint). Cost O(journal entries since cp).
    void record(const TetMesh& mesh, const Checkpoint& cp);
    void clear();

    /// False if the change cannot be replayed: it journalled a removal that the
    /// frozen-region protection counts (TetMesh::set_protect_fixed).
    bool replayable() const { return m_replayable; }

    /// The vertices whose neighbourhood the change rewrites: those of the tets
    /// it removed or created (not those of neighbours whose adjacency only was
    /// re-glued) and the pre-existing vertices it wrote. New vertices are not
    /// listed. For the dirty-region test of the speculative rounds.
    const std::vector<VertexId>& vertices() const { return m_vertices; }

    /// True if every element the patch overwrites is in `target` exactly as it
    /// was at the checkpoint on the recording mesh (tet records, vertex records
    /// and positions, bitwise), and so are the positions of the vertices of
    /// the removed and created tets. Then the change is valid on `target` as it
    /// was on the recording mesh.
    bool matches(const TetMesh& target) const;

    /// Applies the change to `target` (journalled; requires matches(target)).
    void apply(TetMesh& target);

    /// After apply(): the handle on the target of a recorded tet handle that
    /// is alive after the change (unchanged tets keep theirs), or kNone if the
    /// recorded tet is dead after the change.
    TetId tet_handle(TetId recorded) const;
    /// True if the recorded tet handle was alive at the checkpoint (then it is
    /// the same tet on the target).
    bool tet_existed(TetId recorded) const;

private:
    struct TetChange {
        TetId id;
        TetMesh::TetRecord before, after;
    };
    struct VertexChange {
        VertexId id;
        TetMesh::VertexRecord before, after;
        Vec3 point_before, point_after;
    };
    struct PointRead {
        VertexId id;
        Vec3 point;
    };
    const TetChange* find_tet(TetId t) const;
    const VertexChange* find_vertex(VertexId v) const;
    TetId map_tet(TetId t) const;
    VertexId map_vertex(VertexId v) const;

    std::vector<TetChange> m_tets;          // ascending id
    // (recorded, target) handles of the elements the change created, ascending
    // recorded handle (few: removed slots are reused first); the targets are
    // set by apply(). Every other handle maps to itself.
    std::vector<std::pair<TetId, TetId>> m_new_tets;
    std::vector<std::pair<VertexId, VertexId>> m_new_vertices;
    std::vector<VertexChange> m_changed;    // ascending id
    std::vector<PointRead> m_points;        // positions read (vertices of removed/created tets not written)
    std::vector<VertexId> m_vertices;       // see vertices()
    bool m_replayable = true;
    // Scratch of record(): (handle, journal position) of first writes.
    std::vector<std::pair<std::int32_t, std::size_t>> m_scratch;
};

}  // namespace remesh

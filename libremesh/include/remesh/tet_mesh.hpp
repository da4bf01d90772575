#pragma once
/// @file tet_mesh.hpp
/// @brief The tetrahedral mesh: flat arrays with integer handles, face
/// adjacency, one incident tet per vertex (stars are walked through
/// adjacency), boundary face markers, per-vertex attributes, and an undo
/// journal so that local edits are transactions (check, apply while
/// journalling, verify, commit or roll back).

#include <remesh/export.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/types.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace remesh {

/// Where a vertex may move without changing the domain (reference §3.2.4).
enum class VertexKind : std::uint8_t {
    interior = 0,  ///< inside the domain
    facet = 1,     ///< on a flat boundary region: moves in the plane (normal in VertexData::dir)
    segment = 2,   ///< on a straight ridge: moves on the line (direction in VertexData::dir)
    corner = 3,    ///< cannot move without changing the domain (corners, curved surfaces)
};

/// Garland-Heckbert quadric Q(x) = x^T A x + 2 b^T x + c (reference eqs. 3.2-3.4).
struct Quadric {
    Mat3 A = Mat3::Zero();
    Vec3 b = Vec3::Zero();
    double c = 0.0;
    double operator()(const Vec3& x) const { return x.dot(A * x) + 2.0 * b.dot(x) + c; }
    Vec3 gradient(const Vec3& x) const { return 2.0 * (A * x + b); }
    Quadric& operator+=(const Quadric& o) { A += o.A; b += o.b; c += o.c; return *this; }
};

/// Per-vertex attributes, journalled with the vertex.
struct VertexData {
    VertexKind kind = VertexKind::interior;
    bool fixed = false;          ///< never moved or removed (prescribed vertices)
    Vec3 dir = Vec3::Zero();     ///< facet: unit plane normal; segment: unit line direction (zero on a bent feature line)
    Quadric quadric;             ///< quadric of the original incident boundary faces
    Vec3 home = Vec3::Zero();    ///< original position of a boundary vertex
    int marker = 0;              ///< point marker from the input file
};

/// The tets around an edge (a,b), in rotational order.
/// Tet i is (a, b, ring[i], ring[i+1]) up to an even permutation, i.e.
/// orient3d(a, b, ring[i], ring[i+1]) > 0. For an interior edge
/// ring.size() == tets.size() and the ring closes (ring[m] == ring[0]
/// implied); for a boundary edge ring.size() == tets.size() + 1 and
/// ring.front(), ring.back() lie on the two boundary faces.
struct EdgeRing {
    VertexId a = kNone, b = kNone;
    std::vector<TetId> tets;
    std::vector<VertexId> ring;
    bool boundary = false;
};

/// Opaque position in the journal, returned by TetMesh::checkpoint().
struct Checkpoint {
    std::size_t position = 0;
    int depth = 0;
};

/// What changed since an open checkpoint (TetMesh::changes_since): the state
/// at the checkpoint of every tet slot and vertex that was written since.
struct JournalChanges {
    struct TetBefore {
        TetId tet = kNone;
        bool alive = false;  ///< alive at the checkpoint
        TetVertices v{kNone, kNone, kNone, kNone};  ///< vertices at the checkpoint (if alive)
    };
    struct VertexBefore {
        VertexId vertex = kNone;
        bool alive = false;   ///< alive at the checkpoint
        Vec3 position = Vec3::Zero();  ///< position at the checkpoint (if alive)
    };
    std::vector<TetBefore> tets;         ///< ascending handle, each slot once
    std::vector<VertexBefore> vertices;  ///< ascending handle, each vertex once
};

class REMESH_API TetMesh {
public:
    TetMesh() = default;

    /// Build from arrays; reorients negative tets and builds adjacency.
    /// @param threads threads of the build (parallel.hpp: 0 = OpenMP's
    ///        default); the mesh, the report and any error message are the
    ///        same for every thread count.
    /// @throws InvalidMeshError naming the elements on a degenerate or duplicate
    ///         tet, a fold, a face shared by more than two tets, a non-manifold
    ///         boundary edge or vertex, a bad index or a non-finite coordinate.
    static TetMesh from_data(const MeshData& data, BuildReport* report = nullptr, int threads = 0);

    /// Compacted copy (dead slots dropped, ids renumbered in handle order).
    /// Boundary faces are emitted as MarkedFace (marker may be 0).
    /// @param vertex_map if given, receives old handle -> new index (kNone for dead).
    MeshData to_data(std::vector<VertexId>* vertex_map = nullptr) const;

    // ---- sizes and liveness ------------------------------------------------
    int vertex_capacity() const { return static_cast<int>(m_vertices.size()); }
    int tet_capacity() const { return static_cast<int>(m_tets.size()); }
    int num_vertices() const { return vertex_capacity() - static_cast<int>(m_free_vertices.size()); }
    int num_tets() const { return tet_capacity() - static_cast<int>(m_free_tets.size()); }
    bool vertex_alive(VertexId v) const { return m_vertices[v].alive; }
    bool tet_alive(TetId t) const { return m_tets[t].alive; }

    // ---- geometry and connectivity -----------------------------------------
    const Vec3& point(VertexId v) const { return m_points[v]; }
    const TetVertices& tet(TetId t) const { return m_tets[t].v; }
    const VertexData& vertex_data(VertexId v) const { return m_vertices[v].data; }
    /// Tet across local face f of t, or kNone on the boundary.
    TetId neighbor(TetId t, int f) const { return m_tets[t].adj[f] < 0 ? kNone : m_tets[t].adj[f] >> 2; }
    /// Local index of the shared face inside neighbor(t,f).
    int neighbor_face(TetId t, int f) const { return m_tets[t].adj[f] & 3; }
    bool is_boundary_face(TetId t, int f) const { return m_tets[t].adj[f] < 0; }
    /// Marker of boundary face f of t (0 = unmarked; meaningless for interior faces).
    int face_marker(TetId t, int f) const { return m_tets[t].marker[f]; }
    /// Region label of the tet (from the input file; 0 if none).
    int tet_label(TetId t) const { return m_tets[t].label; }
    /// Some tet incident to v, or kNone for an isolated vertex.
    TetId vertex_tet(VertexId v) const { return m_vertices[v].tet; }
    /// Local index (0-3) of v in t, or -1. (Inline: star walks and the
    /// operations call it millions of times.)
    int local_index(TetId t, VertexId v) const {
        const TetVertices& tv = m_tets[t].v;
        for (int i = 0; i < 4; ++i)
            if (tv[i] == v) return i;
        return -1;
    }
    /// The three vertices of local face f of t, outward orientation.
    std::array<VertexId, 3> face_vertices(TetId t, int f) const {
        const TetVertices& tv = m_tets[t].v;
        return {tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]};
    }

    /// All tets incident to v (appended to out after clearing it).
    void vertex_star(VertexId v, std::vector<TetId>& out) const;
    /// All vertices sharing an edge with v (cleared first; sorted).
    void vertex_neighbors(VertexId v, std::vector<VertexId>& out) const;
    /// Some tet containing edge (a,b), or kNone if (a,b) is not an edge.
    TetId find_edge_tet(VertexId a, VertexId b) const;
    /// Ordered ring around edge (a,b). Returns false if (a,b) is not an edge.
    bool edge_ring(VertexId a, VertexId b, EdgeRing& out) const;
    /// True if v lies on a boundary face.
    bool is_boundary_vertex(VertexId v) const { return m_vertices[v].data.kind != VertexKind::interior; }
    /// Signed volume of t (floating point).
    double volume(TetId t) const;

    // ---- mutation (journalled while a checkpoint is open) ------------------
    VertexId add_vertex(const Vec3& p, const VertexData& data = {});
    /// Removes a vertex that no alive tet references.
    void remove_vertex(VertexId v);
    void move_vertex(VertexId v, const Vec3& p);
    void set_vertex_data(VertexId v, const VertexData& data);
    void set_fixed(VertexId v, bool fixed);

    /// The one primitive behind every topological operation: delete `old_tets`
    /// and fill the same region with `new_tets` (positively oriented). Faces of
    /// the cavity boundary are glued to the outside; every interior cavity face
    /// must be matched exactly once. Old boundary faces may disappear and new
    /// ones appear (2-2 flips, boundary edge removal); a new boundary face takes
    /// the marker of an old boundary face sharing an edge with it. New tets take
    /// the label of the first old tet. Vertices left without tets get
    /// vertex_tet == kNone (the caller removes them).
    /// @param created receives the new handles, in the order of new_tets.
    /// @throws std::logic_error if the new tets do not fill the cavity (mesh unchanged).
    void replace_tets(const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                      std::vector<TetId>* created = nullptr);

    // ---- journal ----------------------------------------------------------
    /// Opens a (possibly nested) transaction. Cost O(1).
    Checkpoint checkpoint();
    /// Undo every change since cp, bit-identically; closes cp. Cost O(changes).
    void rollback(const Checkpoint& cp);
    /// Undo every change since cp, closing cp and every checkpoint opened
    /// after it (for unwinding after an exception, when inner transactions
    /// could not close themselves).
    void rollback_nested(const Checkpoint& cp);
    /// Keep the changes since cp; closes cp. Dropping history happens when the
    /// outermost checkpoint commits.
    void commit(const Checkpoint& cp);
    /// Number of open checkpoints.
    int journal_depth() const { return m_depth; }
    /// Entries currently recorded (for tests and diagnostics).
    std::size_t journal_size() const { return m_log.size(); }
    /// Every tet slot and vertex written since cp (which must still be open),
    /// with its state at cp. Cost O(changes). Used by the dynamic mesher to
    /// find the remeshed region and build transfer maps (ch. 8).
    JournalChanges changes_since(const Checkpoint& cp) const;

    /// Removals of protected tets still in the journal while the dynamic
    /// mesher protects its fixed vertices (and, if asked, the tets between
    /// them: DynamicOptions::keep_fixed_tets); an operation's acceptance test
    /// rejects the operation while the count is non-zero, and its rollback
    /// clears it. 0 otherwise.
    long protected_removals() const { return m_protected_removals; }


    /// Axis-aligned bounding box diagonal length of the alive vertices.
    double bbox_diagonal() const;

    /// True if every stored byte of meaning is equal: coordinates (bitwise),
    /// connectivity, adjacency, markers, labels, vertex attributes, free lists.
    /// Used to verify that rollback restores a mesh exactly.
    bool bit_identical(const TetMesh& other) const;

private:
    struct TetRecord {
        TetVertices v{kNone, kNone, kNone, kNone};
        std::array<std::int32_t, 4> adj{-1, -1, -1, -1};  // neighbour*4 + local face, -1 = boundary
        std::array<std::int32_t, 4> marker{0, 0, 0, 0};   // boundary face markers
        std::int32_t label = 0;
        bool alive = false;
    };
    // Positions live in their own array (m_points): quality and smoothing loops
    // read only them, and VertexData is large.
    struct VertexRecord {
        TetId tet = kNone;
        VertexData data;
        bool alive = false;
    };
    enum class Op : std::uint8_t {
        tet_saved, vertex_saved, point_saved, tet_pushed, vertex_pushed,  // vertex_pushed covers m_points too
        free_tet_popped, free_tet_pushed, free_vertex_popped, free_vertex_pushed, protected_removed
    };
    struct Entry {
        Op op;
        std::int32_t index;   // element handle
        std::int32_t slot;    // index into the saved-record buffers
    };

    void save_tet(TetId t);
    void save_vertex(VertexId v);
    void save_point(VertexId v);
    bool journaling() const { return m_depth > 0; }
    TetId allocate_tet();
    void free_tet(TetId t);
    void set_adj(TetId t, int f, std::int32_t code);
    // replace_tets' steps: the journal's note of removed frozen tets, and each
    // touched vertex's incident tet re-pointed to a live one.
    void note_protected_removals(const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets);
    void repoint_vertices(std::vector<VertexId>& touched, const std::vector<TetId>& created);
    void build_adjacency(int threads);  // used by from_data; threads already resolved

    std::vector<TetRecord> m_tets;
    std::vector<VertexRecord> m_vertices;
    std::vector<Vec3> m_points;
    std::vector<TetId> m_free_tets;
    std::vector<VertexId> m_free_vertices;

    std::vector<Entry> m_log;
    std::vector<TetRecord> m_saved_tets;
    std::vector<VertexRecord> m_saved_vertices;
    std::vector<Vec3> m_saved_points;
    int m_depth = 0;
    bool m_protect_fixed = false;
    bool m_protect_frozen_tets = false;
    long m_protected_removals = 0;

    friend class MeshPatch;         // src/core/mesh_patch.hpp: records and replays journalled changes
    friend class TetMeshInternals;  // src/core/tet_mesh_internals.hpp: the parallel and dynamic code's access

    // Reached through TetMeshInternals only.
    /// While on, replace_tets journals every removed tet that takes a fixed
    /// vertex out of the mesh (a cavity swallowing it) — and, with
    /// frozen_tets too, every removed tet whose four vertices are all fixed —
    /// and protected_removals() counts those entries.
    void set_protect_fixed(bool on, bool frozen_tets) {
        m_protect_fixed = on;
        m_protect_frozen_tets = on && frozen_tets;
    }
    /// Makes this mesh a copy of src's state (everything bit_identical
    /// compares, plus the frozen-region protection flag and count) without
    /// src's journal. This mesh's journal must be closed. Reuses this mesh's
    /// allocations, so a repeated copy costs no allocation. Used for the
    /// per-thread copies of speculative rounds (src/ops/speculative_rounds.hpp).
    void assign_state(const TetMesh& src);
    /// Brings this mesh from src's state at src's open checkpoint cp (which
    /// this mesh must equal, with a closed journal) to src's current state,
    /// bit-identically, by copying every element src journalled since cp and
    /// the free lists. Cost O(changes since cp + free-list lengths).
    void assign_changes(const TetMesh& src, const Checkpoint& cp);

};

}  // namespace remesh

#pragma once
// Face removal (reference §3.1.2, §4.2.2): the 2-3 flip, optimal multi-face
// removal (Shewchuk's algorithm, the inverse of edge removal), and the 2-2
// flip on a flat boundary (Figure 3.2).
//
// Multi-face removal. Let f be an interior face with apexes a (on the tet t
// the face is given by) and b (across f). A face g is sandwiched between a
// and b if its two tets are conv(a ∪ g) and conv(b ∪ g). An m-face removal
// picks a set F of m sandwiched faces that contains f and whose union is a
// triangulated disk with all its vertices on its boundary (its dual graph is
// a tree); it deletes the 2m tets conv(a ∪ g), conv(b ∪ g), g ∈ F, and
// creates the m+2 tets conv(a ∪ b ∪ e), one per boundary edge e of the union:
// they are the tets around the new edge ab.
#include "ops/operation.hpp"

#include <array>
#include <limits>
#include <vector>

namespace remesh {

/// Which face removals remove_face may perform.
struct FaceRemovalOptions {
    bool flip_23 = true;     ///< 2-3 flips (single face removal)
    bool multi_face = true;  ///< m-face removal, m >= 2 (needs flip_23)
    bool flip_22 = true;     ///< 2-2 flip across a flat boundary edge of the face
    /// At most this many sandwiched faces are explored around f (the rest are
    /// treated as not sandwiched: the result stays valid, only the search shrinks).
    int max_faces = 64;
};

/// The sandwiched faces reachable from f through shared edges (§3.1.2).
struct SandwichedFaces {
    VertexId a = kNone, b = kNone;
    struct Face {
        /// Oriented so that orient3d(v0, v1, v2, b) > 0 (a on the other side).
        std::array<VertexId, 3> v{};
        TetId ta = kNone, tb = kNone;  ///< conv(a ∪ g) and conv(b ∪ g)
        /// nbr[e]: index of the sandwiched face across edge e = (v[e], v[e+1 mod 3]), or -1.
        std::array<int, 3> nbr{-1, -1, -1};
        /// q[e]: quality of the new tet (a, b, v[e], v[e+1]) that edge e creates
        /// when it bounds the removed set; -infinity unless exactly positive.
        std::array<double, 3> q{};
    };
    std::vector<Face> faces;  ///< faces[0] is f
};

/// An optimal set of faces to remove.
struct FaceSetChoice {
    /// Worst quality of the new tets; -infinity if no valid set exists.
    double quality = -std::numeric_limits<double>::infinity();
    std::vector<int> faces;  ///< indices into SandwichedFaces::faces, faces[0] == 0
    bool valid() const { return quality > -std::numeric_limits<double>::infinity(); }
};

/// Collects the sandwiched faces reachable from face f of tet t and the
/// qualities of the candidate new tets. Regions are never mixed: only faces
/// whose two tets carry the label of t count; empty if f is a boundary face
/// or an interface between regions.
SandwichedFaces sandwiched_faces(const TetMesh& mesh, TetId t, int f, const QualityOptions& q, int max_faces = 64);

/// Tree DP of Shewchuk's multi-face removal: the set F containing faces[0]
/// that maximizes the worst new tet. With multi == false only {f} (2-3 flip).
/// Exact when the dual graph of the sandwiched faces is a tree or has one
/// cycle (every spanning tree is tried); with more cycles the search is
/// restricted to subtrees of one spanning tree (still valid, maybe not optimal).
FaceSetChoice optimal_face_set(const SandwichedFaces& g, bool multi = true);

/// Attempts to remove interior face f of tet t: optimal multi-face removal (or
/// only a 2-3 flip), then, if that is not possible or not an improvement, a
/// 2-2 flip across a flat boundary edge of f. Same acceptance rules as every
/// operation (operation.hpp). Statistics: an attempt (and its time) counts
/// as multi_face_removal when multi-face removal is enabled and more than one
/// sandwiched face is reachable, else as face_removal; a success counts as the
/// operation performed: face_removal for a 2-3 flip (m = 1),
/// multi_face_removal for m >= 2. 2-2 attempts (a flat boundary edge of f is
/// found) count as flip_22.
OpOutcome remove_face(TetMesh& mesh, TetId t, int f, const OpContext& ctx, const FaceRemovalOptions& opt = {});

/// Only the 2-2 flip part of remove_face: tries each edge of interior face f
/// of t whose two other faces in t and its neighbour are boundary faces.
OpOutcome flip_22(TetMesh& mesh, TetId t, int f, const OpContext& ctx);

}  // namespace remesh

#pragma once
// The optimal star-shaped cavity for inserting a vertex at p (reference
// §3.4.1, Listing 3.1, with the §3.4.4 heuristics: a subgraph within
// directed distance 6 of the roots and the depth exaggeration of Table 3.3).
#include "ops/operation.hpp"

#include <vector>

namespace remesh {

struct CavityOptions {
    int max_depth = 6;  ///< directed path length limit from the roots (§3.4.4)
    /// Table 3.3: factor on the quality of edges leaving a tet of depth 0,1,2,3,4+.
    std::array<double, 5> depth_factor = {1.0, 1.6, 2.3, 2.9, 3.3};
    /// Size control (Listing 6.2): the cavity may delete no vertex, so that an
    /// insertion always adds one. (Off: as before, interior vertices may be
    /// deleted, fixed ones included; the dynamic schedule guards those itself.)
    bool keep_vertices = false;
    /// Rounds of the keep-vertices repair: a deleted vertex makes one of its
    /// tets anti-cavity and the labelling is redone.
    int keep_vertices_rounds = 12;
};

struct Cavity {
    std::vector<TetId> tets;              ///< I: tets to delete
    std::vector<TetVertices> new_tets;    ///< J: one tet per cavity face, the new vertex marked kNone
    double worst_new = 0.0;               ///< worst quality among J (with p in place)
};

/// A boundary face given as (tet, local face).
using FaceRef = std::pair<TetId, int>;

/// Computes the optimal cavity for p with the given roots (tets that contain
/// p: one for an interior point, the owner of a boundary face for a point on
/// it, every tet around a boundary edge for a point on it). `split` lists the
/// boundary faces p splits (the face, or the two faces of the edge, p was
/// placed on; p may be off their plane by rounding): they get no new tet, and
/// the faces (p, edge) of the new tets replace them. Returns false if no valid
/// cavity exists (a new tet would be degenerate or inverted).
bool find_optimal_cavity(const TetMesh& mesh, const Vec3& p, const std::vector<TetId>& roots,
                         const std::vector<FaceRef>& split, const QualityOptions& quality,
                         const CavityOptions& options, Cavity& out);

}  // namespace remesh

#pragma once
// Vertex insertion with the optimal cavity and cavity improvement (reference
// §3.4, Listings 3.2-3.3) and InsertionPass (§4.2.4, Listing 4.4).
#include "ops/operation.hpp"
#include "ops/optimal_cavity.hpp"
#include "ops/smoothing.hpp"
#include "passes/topological_pass.hpp"

#include <remesh/boundary.hpp>

#include <vector>

namespace remesh {

class SpeculativeRounds;  // ops/speculative_rounds.hpp

struct InsertionOptions {
    CavityOptions cavity{};
    SmoothingOptions smoothing{};         ///< used by cavity improvement
    TopologicalPassOptions topological{}; ///< used by cavity improvement
    bool boundary_insertion = true;       ///< also try boundary-face barycenters and boundary-edge midpoints
    bool smooth_cavity = true;            ///< smooth during cavity improvement (off: topological passes only)
    int improve_attempts = 8;             ///< Listing 3.2
    int max_improve_tets = 250;           ///< Listing 3.2: stop smoothing once |K| reaches this
    /// Cavity smoothing visits the vertices of tets of K with quality at most
    /// this factor times the worst deleted tet's (the ones success depends on).
    double smoothing_margin = 1.25;
    /// Cavity improvement skips its smoothing phase (and the insertion fails)
    /// when the topological phase leaves the cavity's worst quality below this
    /// fraction of the worst deleted tet's; 0 never skips. Only consulted
    /// when the insertion must improve quality and no size limits are set.
    double abandon_ratio = 0.75;
    ClassificationOptions classification{};     ///< for classifying new boundary vertices
};

/// AttemptInsert (Listing 3.3): insert a vertex at p, whose containing tets
/// are `roots`, into the optimal cavity, improve the cavity, and keep the
/// result only if the worst tet of K beats the worst deleted tet (§3.4.3).
/// `home` is the vertex's home position for quadric smoothing (== p inside).
/// `split` lists the boundary faces p lies on (empty for an interior point).
/// Vertices strictly inside the cavity leave the mesh (with
/// opt.cavity.keep_vertices there are none).
/// Cavity improvement always hill-climbs; with ctx.require_improvement ==
/// false (size control) the final quality test is skipped. ctx.size_limits,
/// if set, must accept every edge at the new vertex (size/size_limits.hpp).
OpOutcome attempt_insert(TetMesh& mesh, const Vec3& p, const Vec3& home, const std::vector<TetId>& roots,
                         const std::vector<FaceRef>& split, const InsertionOptions& opt, const OpContext& ctx);

/// VertexInsertSize (Listing 6.2): insertion at the midpoint of edge (a, b)
/// (roots: the tets around it; a boundary edge splits its two boundary faces,
/// unless opt.boundary_insertion is false: then no-op). Fails if the edge
/// still exists afterwards. Size control calls it with
/// ctx.require_improvement = false and opt.cavity.keep_vertices = true.
OpOutcome split_edge(TetMesh& mesh, VertexId a, VertexId b, const InsertionOptions& opt, const OpContext& ctx);

/// InsertionPass (Listing 4.4): for each tet of K still alive, try its
/// boundary-face barycenters, then its barycenter, then its boundary-edge
/// midpoints, stopping at the first success. Returns K'.
/// With `spec` and at least kInsertionSpeculativeMin tets, the tets are
/// attempted in speculative rounds on ctx.threads threads
/// (speculative_rounds.hpp): same result for every thread count.
std::vector<TetId> insertion_pass(TetMesh& mesh, const std::vector<TetId>& K, const InsertionOptions& opt,
                                  const OpContext& ctx, SpeculativeRounds* spec = nullptr);

/// Insertion attempts cost milliseconds (cavity improvement), so rounds pay
/// off from fewer candidates than the other passes.
constexpr long kInsertionSpeculativeMin = 256;

}  // namespace remesh

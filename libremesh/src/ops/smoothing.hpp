#pragma once
// Nonsmooth optimization-based vertex smoothing after Freitag, Jones and
// Plassmann (reference §3.2, internal header), with constrained smoothing of
// flat boundary regions and ridges (§3.2.4), quadric smoothing of curved
// boundaries (§3.2.5) and, for comparison only, Laplacian smoothing.
//
// Smoothing vertex v maximizes f(v) = min_i f_i(v) over the smooth quality
// functions of v's incident tets (quality_functions(): six signed dihedral
// sines per tet for the (biased) minimum sine measure, the measure itself for
// the smooth measures), plus the vertex quality α − β·Q̂(v) in quadric mode
// (eq. 3.6). One iteration:
//   1. active set A = functions within active_set_tolerance (3%) of f
//      (§3.2.1), projected onto the facet plane / segment line for
//      constrained vertices BEFORE the direction is computed (Figure 3.8b);
//   2. search direction d = point of minimum norm in the convex hull of the
//      active gradients (min_norm_point). Refinement of the reference: the
//      same is done for the nested active sets of tolerance 0.3%, 0.03%, ...,
//      down to the exact minimum, and the direction whose linear model
//      promises the largest gain is used first. With 3% alone a function 2%
//      above the minimum can block every direction (its gradient puts the
//      origin in the hull) although moving would still help; at a true
//      nonsmooth optimum (exact ties) every hull contains the origin and the
//      vertex is optimal;
//   3. nonsmooth line search (§3.2.2): linearize every function along d and
//      step to where the linearized minimum stops increasing, i.e. walk its
//      lower envelope across the points where the active set changes, within
//      a trust radius (initially L/4, L the local edge length; it shrinks to
//      the accepted step after a halving and doubles after a full step);
//      halve the step until the true minimum strictly improves (at most
//      max_halvings times), else try the next direction;
//   4. stop when two consecutive iterations gain less than min_improvement
//      (relative), no direction improves, or after max_iterations.
// The move is applied only if the objective gains more than 1e-12 (so no
// move is made for rounding noise) and every incident tet is positively
// oriented at the final position (exact orient3d), inside a TetMesh
// checkpoint so that OpContext::accept can veto it (then it is rolled back).
// With OpContext::size_limits the edges at v must satisfy the size rule
// (size/size_limits.hpp); if the optimum violates it, the step is halved back
// toward the start while the objective still gains.
// In fixed and constrained modes the objective is the worst incident tet
// quality, which therefore strictly improves.
#include "ops/operation.hpp"
#include "quality/opposite_face.hpp"
#include "quality/star_kernel.hpp"

#include <remesh/boundary.hpp>
#include <remesh/tet_mesh.hpp>

#include <array>
#include <limits>
#include <vector>

namespace remesh {

/// How boundary vertices are smoothed (§3.2.3).
// BoundaryMode (fixed / constrained / quadric) is public: remesh/boundary.hpp.

/// Parameters of vertex smoothing. Defaults follow the reference.
struct SmoothingOptions {
    /// Boundary treatment (§3.2.3). Vertices with VertexData::fixed never move in any mode.
    BoundaryMode boundary = BoundaryMode::constrained;
    /// A function is active if f_i <= f + tol·|f|, f the current minimum (§3.2.1: 3%).
    double active_set_tolerance = 0.03;
    /// Maximum number of search-direction / line-search iterations per vertex.
    int max_iterations = 50;
    /// An iteration whose gain is below this fraction of the objective ends
    /// the optimization (relative, so that meshes with very poor tets, whose
    /// qualities are ~1e-5, still converge).
    double min_improvement = 1e-5;
    /// A move is made only if it raises the objective by more than this
    /// (quality units). The default only rejects rounding-level gains; the
    /// static schedule raises it so that passes do not keep nudging vertices
    /// by amounts no success measure (§4.3) can see.
    double min_accepted_gain = 1e-12;
    /// Maximum number of step halvings in one line search (§3.2.2).
    int max_halvings = 30;
    /// The optimization ends once the objective (the star's worst function)
    /// reaches this value: a run with angle goals needs no more once every
    /// tet of the star meets them (the static schedule sets it from
    /// ImproveOptions' goals, goal_sufficient_quality). +inf: to the optimum.
    double sufficient_objective = std::numeric_limits<double>::infinity();
    /// Quadric offset α of eq. 3.5 (reference default 0.8, Table 3.1).
    double quadric_offset = 0.8;
    /// Quadric scale β of eq. 3.5 (reference default 500, Table 3.1).
    ///
    /// Normalization: the quadric Q_v(x) = Σ_i d_i(x)² of VertexData::quadric
    /// (the sum over the original boundary faces at v of the squared
    /// distances to their planes, eq. 3.2) has units of length², so the
    /// vertex quality is α − β·Q̂_v(x) with
    ///     Q̂_v(x) = Q_v(x) / L_v²,
    /// L_v² = the mean squared length of the link edges of v (the edges of
    /// v's incident tets not containing v, taken at the start of the call, so
    /// independent of where v moves). This makes the vertex quality
    /// dimensionless and scale invariant and keeps its cost O(star). With the
    /// defaults, a vertex of a smooth surface (about six incident faces) whose
    /// worst tet has quality q < α may leave the surface by about
    /// L·sqrt((α − q)/(6β)), i.e. ~1% of the local edge length for q = 0.5.
    /// Measured with biased min sine, 3 passes: the mean distance of the
    /// boundary vertices to the original boundary is 0.065% (knight_delaunay)
    /// and 0.055% (octopus) of the bbox diagonal at α = 0.8, β = 500, against
    /// ~0.05% of the bbox size in Table 3.1 (which samples the whole surface);
    /// it grows with α and shrinks with β as in Table 3.1, and α = 0 moves
    /// nothing. Q is evaluated about the home position so that rounding in
    /// Q(home) ≈ 0 cannot cause moves.
    double quadric_scale = 500.0;
    /// Laplacian smoothing instead of optimization (comparison only): move to
    /// the average of the neighbours (projected onto the facet plane / segment
    /// line in constrained mode) if that strictly improves the objective and
    /// inverts nothing.
    bool laplacian = false;
};

/// Reusable buffers for smooth_vertex (keep one per thread to avoid
/// allocation in the hot path), plus the results of the last call.
struct SmoothingWorkspace {
    // ---- results of the last call (all zero/empty if the vertex was not
    // movable under the boundary mode) ------------------------------------
    bool moved = false;
    int iterations = 0;                 ///< optimization iterations performed
    double objective_before = 0.0;      ///< min over all functions (incl. quadric term) before
    double objective_after = 0.0;       ///< ... after (== before if not moved)
    double worst_tet_before = 0.0;      ///< worst incident tet quality before
    double worst_tet_after = 0.0;       ///< ... after (== before if not moved)
    /// Incident tets of the vertex (the changed tets when moved).
    std::vector<TetId> star;
    /// Set by a caller that has just filled `star` with vertex_star(v) of the
    /// current mesh (the smoothing pass's convergence test), so that
    /// smooth_vertex(v) need not walk it again. Every call resets it.
    VertexId star_of = kNone;

    // ---- scratch ---------------------------------------------------------
    /// Per star tet: the face (a,b,c) with (a,b,c,v) an even permutation,
    /// with its geometry precomputed (v is the only vertex that moves).
    std::vector<OppositeFace> opposite;
    StarFaces faces;  ///< the same, structure of arrays (sine measures: the star kernel)
    std::vector<double> values;
    std::vector<Vec3> gradients;
    int functions_per_tet = 0;
    std::vector<double> trial_values;  ///< functions at the line search's last trial point
    std::vector<Vec3> trial_gradients;
    std::vector<Vec3> active;
    std::vector<double> slopes;
    std::vector<int> near;
    std::vector<int> live;    ///< envelope_step scratch
    std::vector<int> lowest;  ///< envelope_step: the functions of least value
    std::vector<VertexId> neighbors;
};

/// True if v may move under `mode`: alive, not fixed, and interior, or a
/// facet/segment vertex in constrained mode, or any boundary vertex in
/// quadric mode.
bool vertex_movable(const TetMesh& mesh, VertexId v, BoundaryMode mode);

/// The quadric vertex quality α − β·Q̂_v(x) of eq. 3.5 with the normalization
/// documented at SmoothingOptions::quadric_scale (L² computed from the
/// current star of v). +infinity for interior vertices.
double quadric_vertex_quality(const TetMesh& mesh, VertexId v, const Vec3& x, const SmoothingOptions& opt);

/// @brief Smooth one vertex (§3.2), reusing the buffers of @p ws.
/// Records an attempt (for movable vertices only), a success and the time in
/// ctx.stats[OpKind::smoothing]. ctx.require_improvement is ignored: smoothing
/// always requires a strict improvement of its objective. In quadric mode the
/// objective includes the vertex quality, so the worst incident tet may
/// decrease, but never below the previous objective.
/// @return true if the vertex moved (ws.star then lists the changed tets).
bool smooth_vertex(TetMesh& mesh, VertexId v, const SmoothingOptions& opt, const OpContext& ctx,
                   SmoothingWorkspace& ws);

/// @brief As above with a temporary workspace. On success `created` lists the
/// incident tets (same handles, new shape), `removed` is empty.
OpOutcome smooth_vertex(TetMesh& mesh, VertexId v, const SmoothingOptions& opt, const OpContext& ctx);

}  // namespace remesh

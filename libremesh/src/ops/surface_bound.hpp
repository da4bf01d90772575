#pragma once
// The hausdorff boundary mode's acceptance test (docs/hausdorff.md): an
// operation may change the boundary only if the new surface S stays within ε
// of the reference surface S₀ both ways. Used like the spire guard: a
// snapshot of the boundary faces of the tets an operation replaces or
// reshapes, taken before it, and a test on the tets it leaves, after it.
//
// Invariant: before every operation, every point of S is within ε of S₀ and
// every point of S₀ within ε of S (it holds at the start, S = S₀). An
// operation replaces the boundary faces F_old by F_new and keeps every other
// face. It is accepted only if
//  (1) every face of F_new is within ε of S₀ (triangle_within with the input
//      triangles near it as pieces) — the other faces of S did not change;
//  (2) every point of S₀ within ε of F_old is within ε of F_new ∪ R, R the
//      unchanged boundary faces around the patch — a point of S₀ farther than
//      ε from F_old was within ε of a face outside F_old, which is still there.
// So the invariant holds after it, and at the end of the run the two-sided
// (Hausdorff) distance between input and output surfaces is at most ε.
#include "geometry/curve_distance.hpp"
#include "geometry/surface_distance.hpp"
#include "ops/operation.hpp"

#include <array>
#include <limits>
#include <vector>

namespace remesh {

/// The reference surface and the bound. Not owned by OpContext.
struct SurfaceBound {
    const SurfaceDistance* reference = nullptr;
    /// The reference's feature lines (feature_edges of core/feature_edges.hpp),
    /// or null: a segment vertex's feature edges stay within ε of them both
    /// ways (feature_bound_holds).
    const CurveDistance* features = nullptr;
    /// ε, absolute. The tests use ε·(1 − 1e-6): a margin for the rounding of
    /// the distances, far above it for any ε above 1e-9 of the mesh's size.
    double eps = 0.0;
    /// Levels of subdivision of triangle_within (geometry/triangle_cover.hpp).
    int max_depth = 3;
    /// Smoothing moves a free boundary vertex in the plane that keeps the
    /// domain's volume unless its worst tet's quality is below this
    /// (ops/smoothing.cpp). The static schedule sets it a margin above the
    /// mesh's worst quality before each pass; +inf leaves every vertex free.
    double free_below = std::numeric_limits<double>::infinity();
};

/// One boundary face: sorted vertex ids and the corners' positions.
struct PatchFace {
    std::array<VertexId, 3> key;
    Triangle3 corners;
};

/// The boundary faces of a set of tets before an operation (empty when
/// ctx.surface_bound is null).
struct SurfaceSnapshot {
    std::vector<PatchFace> faces;
};

SurfaceSnapshot surface_snapshot(const TetMesh& mesh, const std::vector<TetId>& before, const OpContext& ctx);

/// True if the change from the snapshot to the boundary faces of `after`
/// (alive tets) keeps the invariant above, or if ctx.surface_bound is null.
bool surface_bound_holds(const TetMesh& mesh, const std::vector<TetId>& after, const SurfaceSnapshot& before,
                         const OpContext& ctx);

/// A change of the mesh's feature edges, from the segments `before` to
/// `after` (a segment vertex moved: (a, v), (v, b) before and after; one
/// contracted into its feature neighbour b: (a, v), (v, b) before, (a, b)
/// after). The feature lines' invariant is that of the surface, one
/// dimension down: every point of the mesh's feature edges is within ε of
/// the reference's feature lines, and every point of those within ε of the
/// mesh's feature edges. The change keeps it if
///  (1) every segment of `after` is within ε of the reference lines, and
///  (2) every point of the reference lines within ε of `before` is within ε
///      of `after` ∪ `ring`, the unchanged feature edges at the chain's ends
///      (feature_ring); the other points kept their cover, which did not move.
/// True when ctx.surface_bound or its feature lines are null.
bool feature_lines_hold(const std::vector<Segment3>& before, const std::vector<Segment3>& after,
                        const std::vector<Segment3>& ring, const OpContext& ctx);

/// The other ends of a segment vertex's two feature edges, `star` its tets.
/// They are among its boundary neighbours on a feature (segment or corner
/// vertices). If there are more than two (a flip, or a feature line that
/// zigzags over a triangulation, joined it to another feature vertex by an
/// edge that is no feature), they are the ones whose edge is within ε of the
/// reference's feature lines, which every feature edge is (the invariant of
/// feature_lines_hold; `bound` may be null). False if that leaves other
/// than two.
bool feature_neighbors(const TetMesh& mesh, VertexId v, const std::vector<TetId>& star, const SurfaceBound* bound,
                       VertexId& a, VertexId& b);

/// Appends the feature edges at e other than (e, exclude): a segment
/// vertex's two (feature_neighbors), or those of a corner's boundary edges to
/// feature vertices that are within ε of the reference's feature lines.
/// Nothing without a bound. Test (2) of feature_lines_hold needs them: the
/// reference line past a chain's end is covered by them, and near the end
/// by both them and the chain.
void feature_ring(const TetMesh& mesh, VertexId e, VertexId exclude, const SurfaceBound* bound,
                  std::vector<Segment3>& out);

}  // namespace remesh

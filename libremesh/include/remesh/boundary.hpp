#pragma once
/// @file boundary.hpp
/// @brief Boundary classification (reference §3.2.4): every boundary vertex
/// becomes a facet, segment or corner vertex with the plane or line it may
/// move on; boundary vertices also get their Garland-Heckbert quadric and
/// home position (§3.2.5).

#include <remesh/export.hpp>
#include <remesh/tet_mesh.hpp>

#include <string>

namespace remesh {

/// How smoothing may move boundary vertices.
enum class BoundaryMode {
    fixed,        ///< boundary vertices never move
    constrained,  ///< facet vertices move in their plane, segment vertices on their line, corners never (§3.2.4)
    quadric,      ///< every boundary vertex moves, held near its original surface by its quadric (§3.2.5)
    /// The surface may move and be re-triangulated (smoothing, contraction,
    /// insertion, flips of boundary edges) while it stays within a distance
    /// EPS of the input surface both ways (BoundaryOptions::hausdorff;
    /// docs/hausdorff.md); feature edges, corners and marker borders stay.
    hausdorff,
};
/// "fixed", "constrained", "quadric" or "hausdorff": the value of the CLI's --boundary
/// and of the Python module's boundary= keyword.
REMESH_API const char* boundary_mode_name(BoundaryMode m);
/// Inverse of boundary_mode_name.
/// @throws OptionError listing the valid names.
REMESH_API BoundaryMode parse_boundary_mode(const std::string& name);

/// How classify_boundary recognizes facets and segments.
struct ClassificationOptions {
    /// Two boundary faces sharing a vertex are coplanar when they are exactly
    /// coplanar (exact orient3d), or when the angle between their normals is
    /// below this many radians. The default only absorbs floating-point noise
    /// in coordinates of nominally flat faces (e.g. a rotated cube); set 0 for
    /// exact coplanarity only. The same tolerance (as a sine) decides whether
    /// two ridge edges through a vertex are collinear.
    double coplanar_tolerance = 1e-9;
    /// Faces with different markers are never merged into one facet, so the
    /// ridge between two marked regions is a segment even when flat.
    bool respect_markers = true;
    /// Degrees; 0 (default): off. If > 0, vertices are classified by feature
    /// edges instead of planar regions: a boundary edge is a feature edge
    /// when the normals of its two faces differ by more than this angle or
    /// their markers differ (with respect_markers). A vertex on no feature
    /// edge is a facet vertex (a free point of a possibly curved surface,
    /// `dir` its mean normal), on two a segment vertex (`dir` their
    /// direction if they are collinear, zero where the feature line bends by
    /// less than the feature angle), otherwise (one, three and more, or two
    /// turning by more than the angle) a corner. Used by the hausdorff
    /// boundary mode (Mmg's default angle is 45°).
    double feature_angle = 0.0;
    /// Threads of classify_boundary (parallel.hpp: 0 = OpenMP's default); the
    /// classification does not depend on it.
    int threads = 0;
};

/// Counts of the classification.
struct BoundaryClassification {
    long boundary_faces = 0;
    long boundary_vertices = 0;
    long facet_vertices = 0;
    long segment_vertices = 0;
    long corner_vertices = 0;
    /// With ClassificationOptions::feature_angle: the feature edges (faces
    /// folding by more than the angle, or marker borders); 0 otherwise.
    long feature_edges = 0;
};

/// What the hausdorff boundary mode did to the surface (ImproveResult::surface,
/// StepStats::surface). The bound is guaranteed by the operations' test
/// (docs/hausdorff.md); the distances are measured afterwards by sampling
/// both surfaces (corners, edge midpoints and a barycentric grid of 15
/// points per face) against the other surface's AABB tree: each is a lower
/// bound of the true one-sided distance, at most `bound`.
struct SurfaceReport {
    bool active = false;           ///< the hausdorff mode ran (ε > 0)
    double bound = 0.0;            ///< ε, a length
    double diagonal = 0.0;         ///< bounding-box diagonal of the reference (input) surface
    double output_to_input = 0.0;  ///< measured: farthest output-surface sample from the input surface
    double input_to_output = 0.0;  ///< measured: farthest input-surface sample from the output surface
    double volume_before = 0.0;    ///< domain volume of the input
    double volume_after = 0.0;
    long feature_edges = 0;        ///< features found (ClassificationOptions::feature_angle)
    long segment_vertices = 0;     ///< vertices on two feature edges (move along them)
    long corner_vertices = 0;      ///< vertices on one or three and more (never move)
    /// The measured two-sided distance.
    double hausdorff() const { return output_to_input > input_to_output ? output_to_input : input_to_output; }
    /// (after − before) / before.
    double volume_change() const { return volume_before != 0 ? (volume_after - volume_before) / volume_before : 0.0; }
};

/// Classifies every boundary vertex, resetting kind/dir/quadric/home of all
/// vertices (interior vertices get kind interior). The `fixed` flag and the
/// point marker are kept.
REMESH_API BoundaryClassification classify_boundary(TetMesh& mesh, const ClassificationOptions& options = {});

/// Kind of one vertex from its current incident boundary faces (used for
/// vertices created on the boundary); `dir` receives the plane normal or line
/// direction.
REMESH_API VertexKind classify_vertex(const TetMesh& mesh, VertexId v, Vec3& dir, const ClassificationOptions& options = {});

/// True if boundary faces (t0,f0) and (t1,f1) are coplanar in the sense of
/// ClassificationOptions (markers not considered).
REMESH_API bool boundary_faces_coplanar(const TetMesh& mesh, TetId t0, int f0, TetId t1, int f1,
                             double coplanar_tolerance = 1e-9);

/// Quadric (sum of squared distances) of the plane through a triangle (§3.2.5, eq. 3.3).
REMESH_API Quadric triangle_plane_quadric(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace remesh

#pragma once
// The hausdorff boundary mode's set-up for one run (the static schedule) or
// one repair (a dynamic step): the feature classification, the reference
// surface's AABB tree built once on the current boundary, the absolute bound
// for the operations' context, and the report at the end (distances measured
// by sampling, volume change, features).
#include "geometry/surface_distance.hpp"
#include "ops/surface_bound.hpp"

#include <remesh/boundary.hpp>
#include <remesh/options.hpp>
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

/// The boundary faces of the mesh as triangles (outward orientation).
std::vector<Triangle3> boundary_triangles(const TetMesh& mesh);
/// Sum of the tets' signed volumes.
double domain_volume(const TetMesh& mesh);

/// Largest distance from a sample of `surface` (corners, edge midpoints, a
/// barycentric grid of 15 points per face) to `to`.
double sampled_distance(const std::vector<Triangle3>& surface, const SurfaceDistance& to);

class SurfaceReference {
public:
    /// For options.mode == hausdorff with ε > 0: re-classifies the boundary by
    /// features (options.feature_angle) and builds the reference surface and
    /// its feature lines from the current boundary.
    SurfaceReference(TetMesh& mesh, const BoundaryOptions& options, int threads);
    SurfaceReference(const SurfaceReference&) = delete;  // m_bound points at m_reference and m_features
    SurfaceReference& operator=(const SurfaceReference&) = delete;

    /// For OpContext::surface_bound.
    const SurfaceBound* bound() const { return &m_bound; }
    /// SurfaceBound::free_below (between passes only: the passes read it).
    void set_free_below(double quality) { m_bound.free_below = quality; }
    /// The bound, the input's volume and the features found (no distances).
    const SurfaceReport& start() const { return m_start; }
    /// The report for the mesh now (measures both one-sided distances).
    SurfaceReport report(const TetMesh& mesh) const;

private:
    SurfaceDistance m_reference;
    CurveDistance m_features;  // the reference's feature lines
    SurfaceBound m_bound;
    SurfaceReport m_start;
};

}  // namespace remesh

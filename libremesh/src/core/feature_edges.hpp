#pragma once
// The feature edges of a boundary, by the rule of classify_boundary with
// ClassificationOptions::feature_angle > 0 (faces folding by more than the
// angle, or a marker border): the hausdorff mode's reference feature lines.
#include <remesh/boundary.hpp>

#include <array>
#include <vector>

namespace remesh {

/// Pairs (v, w) with v < w, in increasing order; empty if feature_angle <= 0.
std::vector<std::array<VertexId, 2>> feature_edges(const TetMesh& mesh, const ClassificationOptions& opt);

}  // namespace remesh

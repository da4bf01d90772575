#pragma once
// An independent measure of the distance between two triangulated surfaces
// for the hausdorff-mode tests: dense barycentric samples of one against
// every triangle of the other, with a closest-point routine of its own
// (Ericson, Real-Time Collision Detection §5.1.5) instead of the library's
// CGAL-based one.
#include <remesh/tet_mesh.hpp>

#include <array>
#include <vector>

namespace remesh::test {

using Tri = std::array<Vec3, 3>;

/// The boundary faces of a mesh.
std::vector<Tri> surface_triangles(const TetMesh& mesh);
/// Distance from p to triangle t.
double point_triangle_distance(const Vec3& p, const Tri& t);
/// Largest distance from the samples of `from` (a barycentric grid of level
/// `level` per face) to the union of `to`.
double sampled_one_sided(const std::vector<Tri>& from, const std::vector<Tri>& to, int level);

}  // namespace remesh::test

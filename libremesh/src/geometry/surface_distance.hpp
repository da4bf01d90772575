#pragma once
// Distances to a fixed triangulated surface: the reference surface of the
// hausdorff boundary mode (the input boundary, or a dynamic step's surface at
// its start). CGAL's AABB tree, built once per surface; queries are const and
// safe to run from several threads (the tree is built eagerly).
#include <remesh/types.hpp>

#include <array>
#include <memory>
#include <vector>

namespace remesh {

using Triangle3 = std::array<Vec3, 3>;

class SurfaceDistance {
public:
    /// Builds the tree. Degenerate triangles are kept (they are points or
    /// segments of the surface all the same).
    explicit SurfaceDistance(std::vector<Triangle3> triangles);
    ~SurfaceDistance();
    SurfaceDistance(SurfaceDistance&&) noexcept;
    SurfaceDistance& operator=(SurfaceDistance&&) noexcept;
    SurfaceDistance(const SurfaceDistance&) = delete;
    SurfaceDistance& operator=(const SurfaceDistance&) = delete;

    /// Distance from p to the nearest point of the surface (+inf if empty).
    double distance(const Vec3& p) const;
    /// Appends the indices of the triangles that meet the axis-aligned box
    /// [lo, hi] (exact box-triangle intersection).
    void triangles_in_box(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const;
    const Triangle3& triangle(int i) const { return m_triangles[static_cast<size_t>(i)]; }
    int size() const { return static_cast<int>(m_triangles.size()); }
    /// Length of the diagonal of the surface's bounding box.
    double bounding_box_diagonal() const { return m_diagonal; }

private:
    struct Tree;
    std::vector<Triangle3> m_triangles;
    std::unique_ptr<Tree> m_tree;
    double m_diagonal = 0.0;
};

}  // namespace remesh

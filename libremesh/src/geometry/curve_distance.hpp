#pragma once
// Distances to a fixed set of segments: the feature lines of the hausdorff
// boundary mode's reference surface (ops/surface_bound.hpp). CGAL's AABB
// tree, built once; queries are const and safe from several threads.
#include <remesh/types.hpp>

#include <array>
#include <memory>
#include <vector>

namespace remesh {

using Segment3 = std::array<Vec3, 2>;

class CurveDistance {
public:
    explicit CurveDistance(std::vector<Segment3> segments);
    ~CurveDistance();
    CurveDistance(CurveDistance&&) noexcept;
    CurveDistance& operator=(CurveDistance&&) noexcept;
    CurveDistance(const CurveDistance&) = delete;
    CurveDistance& operator=(const CurveDistance&) = delete;

    /// Distance from p to the nearest point of the segments (+inf if none).
    double distance(const Vec3& p) const;
    /// Appends the indices of the segments that meet the box [lo, hi].
    void segments_in_box(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const;
    const Segment3& segment(int i) const { return m_segments[static_cast<size_t>(i)]; }
    int size() const { return static_cast<int>(m_segments.size()); }

private:
    struct Tree;
    std::vector<Segment3> m_segments;
    std::unique_ptr<Tree> m_tree;
};

}  // namespace remesh

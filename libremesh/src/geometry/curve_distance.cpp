// The feature lines' AABB tree (CGAL), as surface_distance.cpp's for faces.
#include "geometry/curve_distance.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <iterator>
#include <limits>

namespace remesh {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using KSegment = Kernel::Segment_3;
using Iterator = std::vector<KSegment>::const_iterator;
using Primitive = CGAL::AABB_segment_primitive<Kernel, Iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
inline Point P(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
}  // namespace

struct CurveDistance::Tree {
    std::vector<KSegment> segments;
    remesh::Tree tree;
};

CurveDistance::CurveDistance(std::vector<Segment3> segments) : m_segments(std::move(segments)), m_tree(new Tree) {
    m_tree->segments.reserve(m_segments.size());
    for (const Segment3& s : m_segments) m_tree->segments.emplace_back(P(s[0]), P(s[1]));
    if (m_segments.empty()) return;
    m_tree->tree.insert(m_tree->segments.begin(), m_tree->segments.end());
    m_tree->tree.build();
    // Built now, so that concurrent queries only read.
    m_tree->tree.accelerate_distance_queries();
    (void)m_tree->tree.squared_distance(P(m_segments.front()[0]));
}

CurveDistance::~CurveDistance() = default;
CurveDistance::CurveDistance(CurveDistance&&) noexcept = default;
CurveDistance& CurveDistance::operator=(CurveDistance&&) noexcept = default;

double CurveDistance::distance(const Vec3& p) const {
    if (m_segments.empty()) return std::numeric_limits<double>::infinity();
    return std::sqrt(CGAL::to_double(m_tree->tree.squared_distance(P(p))));
}

void CurveDistance::segments_in_box(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const {
    if (m_segments.empty()) return;
    const CGAL::Bbox_3 box(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    std::vector<Primitive::Id> ids;
    m_tree->tree.all_intersected_primitives(box, std::back_inserter(ids));
    for (const auto& id : ids) out.push_back(static_cast<int>(id - m_tree->segments.cbegin()));
}

}  // namespace remesh

// The reference surface's AABB tree (CGAL). Only this translation unit and
// triangle_cover.cpp see CGAL's distance code.
#include "geometry/surface_distance.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <iterator>
#include <limits>

namespace remesh {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using KTriangle = Kernel::Triangle_3;
using Iterator = std::vector<KTriangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;
inline Point P(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
}  // namespace

struct SurfaceDistance::Tree {
    std::vector<KTriangle> triangles;
    remesh::Tree tree;
};

SurfaceDistance::SurfaceDistance(std::vector<Triangle3> triangles) : m_triangles(std::move(triangles)), m_tree(new Tree) {
    m_tree->triangles.reserve(m_triangles.size());
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Triangle3& t : m_triangles) {
        m_tree->triangles.emplace_back(P(t[0]), P(t[1]), P(t[2]));
        for (const Vec3& x : t) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    }
    m_diagonal = m_triangles.empty() ? 0.0 : (hi - lo).norm();
    if (m_triangles.empty()) return;
    m_tree->tree.insert(m_tree->triangles.begin(), m_tree->triangles.end());
    m_tree->tree.build();
    // The search structure of distance queries is built lazily by default;
    // build it now so that concurrent queries only read.
    m_tree->tree.accelerate_distance_queries();
    (void)m_tree->tree.squared_distance(P(m_triangles.front()[0]));
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

double SurfaceDistance::distance(const Vec3& p) const {
    if (m_triangles.empty()) return std::numeric_limits<double>::infinity();
    return std::sqrt(CGAL::to_double(m_tree->tree.squared_distance(P(p))));
}

void SurfaceDistance::triangles_in_box(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const {
    if (m_triangles.empty()) return;
    const CGAL::Bbox_3 box(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    std::vector<Primitive::Id> ids;
    m_tree->tree.all_intersected_primitives(box, std::back_inserter(ids));
    for (const auto& id : ids) out.push_back(static_cast<int>(id - m_tree->triangles.cbegin()));
}

}  // namespace remesh

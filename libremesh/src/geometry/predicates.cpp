// Exact predicates: CGAL's statically and dynamically filtered kernel. Only
// this translation unit sees CGAL, so the library's users never do.
#include <remesh/predicates.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace remesh {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
inline Point P(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }
inline int sign_of(CGAL::Sign s) { return s == CGAL::POSITIVE ? 1 : (s == CGAL::NEGATIVE ? -1 : 0); }
}  // namespace

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    // CGAL: orientation(p,q,r,s) = sign det[q-p, r-p, s-p], our convention exactly.
    return sign_of(CGAL::orientation(P(a), P(b), P(c), P(d)));
}

int insphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e) {
    // side_of_oriented_sphere: POSITIVE on the bounded side for positively oriented abcd.
    return sign_of(CGAL::side_of_oriented_sphere(P(a), P(b), P(c), P(d), P(e)));
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) { return CGAL::collinear(P(a), P(b), P(c)); }

int coplanar_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    // coplanar_orientation(p,q,r,s): POSITIVE if r and s are on the same side of pq.
    return sign_of(CGAL::coplanar_orientation(P(a), P(b), P(c), P(d)));
}

}  // namespace remesh

#pragma once
/// @file predicates.hpp
/// @brief Exact geometric predicates (CGAL's filtered exact kernel behind a
/// small interface; CGAL stays private to the library).

#include <remesh/export.hpp>
#include <remesh/types.hpp>

namespace remesh {

/// Sign of (b-a)x(c-a).(d-a), computed exactly: +1 if d lies on the positive
/// side of the oriented plane abc (tet abcd positively oriented), 0 if the four
/// points are coplanar, -1 otherwise.
REMESH_API int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Exact sign of the insphere test for a positively oriented tet abcd: +1 if e
/// lies strictly inside the circumsphere, 0 on it, -1 outside.
REMESH_API int insphere(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Vec3& e);

/// Exactly collinear?
REMESH_API bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);

/// Exactly coplanar? (orient3d == 0)
inline bool coplanar(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return orient3d(a, b, c, d) == 0;
}

/// For coplanar a,b,c,d (with a,b,c not collinear): +1 if c and d lie on the
/// same side of line ab within their plane, 0 if d is on the line, -1 if on
/// opposite sides. Exact.
REMESH_API int coplanar_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

}  // namespace remesh

// Proof of coverage by convexity and subdivision (triangle_cover.hpp).
#include "geometry/triangle_cover.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Simple_cartesian.h>
#include <boost/container/small_vector.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace remesh {

namespace {

// Intersection tests need exact predicates; distances do not (they are
// rounded values either way, and the callers' ε carries a margin for that),
// so they use the plain double kernel, which skips the interval filters.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using DistanceKernel = CGAL::Simple_cartesian<double>;
inline Kernel::Point_3 P(const Vec3& v) { return Kernel::Point_3(v.x(), v.y(), v.z()); }
inline DistanceKernel::Point_3 D(const Vec3& v) { return DistanceKernel::Point_3(v.x(), v.y(), v.z()); }

double squared_point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    if (a == b) return (p - a).squaredNorm();
    return CGAL::squared_distance(D(p), DistanceKernel::Segment_3(D(a), D(b)));
}

struct Box {
    Vec3 lo, hi;
};

double squared_segment_distance(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    if (a == b) return squared_point_segment_distance(a, c, d);
    if (c == d) return squared_point_segment_distance(c, a, b);
    return CGAL::squared_distance(DistanceKernel::Segment_3(D(a), D(b)), DistanceKernel::Segment_3(D(c), D(d)));
}

Box box_of(const Triangle3& t) {
    return {t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])};
}

// Lower bound of the distance between any point of a and any point of b.
double box_gap(const Box& a, const Box& b) {
    const Vec3 gap = (a.lo - b.hi).cwiseMax(b.lo - a.hi).cwiseMax(0.0);
    return gap.norm();
}

// Every point of a farther than eps from every point of b. Two disjoint
// triangles are closest at a corner of one and the other, or at two edges.
// Projection onto a unit axis shortens distances, so two triangles whose
// projections lie more than eps apart on some axis are farther than eps
// apart. Tried on the two normals and the in-plane normals of the edges
// (a cheap separating-axis test) before the exact distances.
bool separated_along(const Vec3& axis, const Triangle3& a, const Triangle3& b, double eps) {
    const double len = axis.norm();
    if (!(len > 0)) return false;
    const Vec3 u = axis / len;
    double alo = INFINITY, ahi = -INFINITY, blo = INFINITY, bhi = -INFINITY;
    for (int k = 0; k < 3; ++k) {
        const double pa = u.dot(a[k]), pb = u.dot(b[k]);
        alo = std::min(alo, pa);
        ahi = std::max(ahi, pa);
        blo = std::min(blo, pb);
        bhi = std::max(bhi, pb);
    }
    return blo - ahi > eps || alo - bhi > eps;
}

bool separated(const Triangle3& a, const Triangle3& b, double eps) {
    const Vec3 na = (a[1] - a[0]).cross(a[2] - a[0]), nb = (b[1] - b[0]).cross(b[2] - b[0]);
    if (separated_along(na, a, b, eps) || separated_along(nb, a, b, eps)) return true;
    for (int k = 0; k < 3; ++k) {
        if (separated_along(na.cross(a[(k + 1) % 3] - a[k]), a, b, eps)) return true;
        if (separated_along(nb.cross(b[(k + 1) % 3] - b[k]), a, b, eps)) return true;
    }
    return false;
}

bool farther_than(const Triangle3& a, const Triangle3& b, double eps) {
    if (separated(a, b, eps)) return true;
    const double eps2 = eps * eps;
    for (int k = 0; k < 3; ++k)
        if (squared_distance_to_triangle(a[k], b) <= eps2 || squared_distance_to_triangle(b[k], a) <= eps2) return false;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (squared_segment_distance(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) <= eps2) return false;
    const Kernel::Triangle_3 ta(P(a[0]), P(a[1]), P(a[2])), tb(P(b[0]), P(b[1]), P(b[2]));
    if (ta.is_degenerate() || tb.is_degenerate()) return true;  // the edges were all tested
    return !CGAL::do_intersect(ta, tb);
}

// --- Coverage of τ by several pieces at once, in τ's plane ------------------
//
// Project the pieces onto τ's plane (along its normal n). A point x of τ
// whose projection lies in the projection P' of a piece P is at most its
// height h(x) = |x − y| from the point y of P over it. The signed height is
// a linear function of the position in the plane, so the points where it
// lies within ±(ε − margin) form a strip, and τ ∩ P' ∩ strip (a convex
// polygon) is within ε of P. Growing P' by a small in-plane margin δ keeps
// the bound up to δ / cos(tilt) (tilt: the angle between the planes), and
// lets adjacent pieces overlap across the seams that rounding would leave
// open. τ is covered if nothing of it remains once those regions of all the
// pieces are cut away. (Clipping to the strip, rather than asking the whole
// of τ ∩ P' to be within ε, lets a piece that leaves the bound somewhere
// still cover the part of τ where it keeps it, which spares most
// subdivisions.)

using Vec2 = Eigen::Vector2d;
// Convex, counter-clockwise. A triangle clipped by a handful of half-planes
// has few corners: kept inline, since the proofs clip millions of them.
using Polygon = boost::container::small_vector<Vec2, 12>;

double cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// The half-plane a·x + b >= 0.
struct HalfPlane {
    Vec2 a;
    double b;
    double side(const Vec2& x) const { return a.dot(x) + b; }
    HalfPlane complement() const { return {-a, -b}; }
};

// The left side of the directed line (p, q), moved outward (to its right) by
// `offset`: cross(q − p, x − p) >= −offset·|q − p|.
HalfPlane left_of(const Vec2& p, const Vec2& q, double offset) {
    const Vec2 d = q - p;
    const Vec2 a(-d.y(), d.x());
    return {a, -a.dot(p) + offset * d.norm()};
}

// The part of convex `poly` in the half-plane h.
Polygon clip(const Polygon& poly, const HalfPlane& h) {
    Polygon out;
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
        const Vec2& p = poly[i];
        const Vec2& q = poly[(i + 1) % n];
        const double sp = h.side(p), sq = h.side(q);
        if (sp >= 0) out.push_back(p);
        if ((sp >= 0) != (sq >= 0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    return out;
}

double polygon_area(const Polygon& p) {
    double a = 0;
    for (size_t i = 0; i < p.size(); ++i) a += cross2(p[i], p[(i + 1) % p.size()]);
    return 0.5 * a;
}

class PlaneCover {
public:
    PlaneCover(const Triangle3& tau, double eps) : m_eps(eps) {
        const Vec3 n = (tau[1] - tau[0]).cross(tau[2] - tau[0]);
        const double len = n.norm();
        if (!(len > 0)) return;
        m_n = n / len;
        m_origin = tau[0];
        m_u = (tau[1] - tau[0]).normalized();
        m_v = m_n.cross(m_u);
        m_tau2 = {to2(tau[0]), to2(tau[1]), to2(tau[2])};
        if (!(polygon_area(m_tau2) > 0)) return;
        m_remaining.push_back(m_tau2);
        m_valid = true;
    }

    // Cuts away the part of τ that the piece provably covers.
    void cut(const Triangle3& piece) {
        if (!m_valid || m_remaining.empty()) return;
        const Vec3 pn = (piece[1] - piece[0]).cross(piece[2] - piece[0]);
        const double plen = pn.norm();
        if (!(plen > 0)) return;
        const Vec3 unit = pn / plen;
        const double c = std::abs(unit.dot(m_n));
        if (c < 0.5) return;  // tilted by more than 60°: the bound would be loose
        Polygon p2 = {to2(piece[0]), to2(piece[1]), to2(piece[2])};
        if (polygon_area(p2) < 0) std::swap(p2[1], p2[2]);
        if (!(polygon_area(p2) > 0)) return;
        // In-plane margin δ and the edge offset that keeps the grown triangle
        // inside P' ⊕ disk(δ): an edge offset o moves a corner of angle θ by
        // o / sin(θ/2).
        const double delta = 1e-3 * m_eps;
        double min_sin_half = 1.0;
        for (int k = 0; k < 3; ++k) {
            const Vec2 e1 = (p2[(k + 1) % 3] - p2[k]).normalized(), e2 = (p2[(k + 2) % 3] - p2[k]).normalized();
            // sin(θ/2) = √((1 − cos θ) / 2)
            const double cos_theta = std::clamp(e1.dot(e2), -1.0, 1.0);
            min_sin_half = std::min(min_sin_half, std::sqrt(0.5 * (1.0 - cos_theta)));
        }
        const double offset = delta * min_sin_half;
        const double limit = m_eps - delta / c;
        if (!(limit > 0)) return;
        // The covered region: grown P' ∩ strip, five half-planes. The strip
        // is drawn a hair inside the limit so that the clipped corners,
        // rounded, still pass the check below.
        std::array<HalfPlane, 5> region_planes;
        for (int k = 0; k < 3; ++k) region_planes[static_cast<size_t>(k)] = left_of(p2[k], p2[(k + 1) % 3], offset);
        // Signed height s(q) = s0 + g·q along n from τ's plane to the piece's.
        const double un = unit.dot(m_n);
        const double s0 = unit.dot(m_origin - piece[0]) / un;
        const Vec2 g(unit.dot(m_u) / un, unit.dot(m_v) / un);
        const double strip = limit * (1.0 - 1e-9);
        region_planes[3] = {-g, strip - s0};  // s(q) <= strip
        region_planes[4] = {g, strip + s0};   // s(q) >= −strip
        Polygon region = m_tau2;
        for (const HalfPlane& h : region_planes) {
            region = clip(region, h);
            if (region.size() < 3) return;
        }
        // The proof's own check, on the region's corners (the height is
        // linear over the convex region, largest at a corner).
        double worst = 0;
        for (const Vec2& q : region) worst = std::max(worst, height(q, piece[0], unit));
        if (!(worst + delta / c <= m_eps)) return;
        // Cut the region out of every remaining polygon: the parts outside
        // half-plane k and inside the ones before it.
        std::vector<Polygon> next;
        next.reserve(m_remaining.size() + 4);
        for (Polygon& r : m_remaining) {
            // Most remaining polygons lie wholly outside one of the
            // half-planes (kept as they are) or wholly inside some (which
            // then cut nothing); only the others are clipped.
            std::array<bool, 5> straddles{};
            bool outside = false;
            for (size_t k = 0; k < region_planes.size() && !outside; ++k) {
                int in = 0;
                for (const Vec2& q : r) in += region_planes[k].side(q) >= 0;
                outside = in == 0;
                straddles[k] = in < static_cast<int>(r.size());
            }
            if (outside) {
                next.push_back(std::move(r));
                continue;
            }
            Polygon inside = std::move(r);
            for (size_t k = 0; k < region_planes.size(); ++k) {
                if (!straddles[k]) continue;
                if (inside.size() < 3) break;
                Polygon out = clip(inside, region_planes[k].complement());
                if (out.size() >= 3 && polygon_area(out) > 0) next.push_back(std::move(out));
                inside = clip(inside, region_planes[k]);
            }
        }
        m_remaining = std::move(next);
        if (m_remaining.size() > kMaxPolygons) m_valid = false;  // too fragmented: give up (conservative)
    }

    /// Nothing of τ is left uncovered — or, with `relevant`, nothing that
    /// lies within eps of one of those triangles.
    bool covered(const std::vector<Triangle3>* relevant) const {
        if (!m_valid) return false;
        if (m_remaining.empty()) return true;
        if (!relevant) return false;
        for (const Polygon& r : m_remaining)
            for (size_t k = 1; k + 1 < r.size(); ++k) {
                const Triangle3 part = {to3(r[0]), to3(r[k]), to3(r[k + 1])};
                for (const Triangle3& o : *relevant)
                    if (!farther_than(part, o, m_eps)) return false;
            }
        return true;
    }

private:
    static constexpr size_t kMaxPolygons = 64;

    Vec2 to2(const Vec3& x) const { return {(x - m_origin).dot(m_u), (x - m_origin).dot(m_v)}; }
    Vec3 to3(const Vec2& q) const { return m_origin + q.x() * m_u + q.y() * m_v; }

    // |x − y|: from the point of τ's plane at q along n to the piece's plane.
    double height(const Vec2& q, const Vec3& p0, const Vec3& unit) const {
        const Vec3 x = m_origin + q.x() * m_u + q.y() * m_v;
        return std::abs(unit.dot(x - p0) / unit.dot(m_n));
    }

    double m_eps;
    bool m_valid = false;
    Vec3 m_n, m_origin, m_u, m_v;
    Polygon m_tau2;
    std::vector<Polygon> m_remaining;
};

class Cover {
public:
    Cover(const std::vector<Triangle3>& pieces, const CoverOptions& opt) : m_pieces(pieces), m_opt(opt) {
        m_eps2 = opt.eps * opt.eps;
        for (const Triangle3& p : pieces) {
            m_piece_boxes.push_back(box_of(p));
            PiecePlane pl;
            const Vec3 n = (p[1] - p[0]).cross(p[2] - p[0]);
            const double len = n.norm();
            // A plane through a needle is unreliable: leave it to the exact distance.
            const double longest = std::sqrt(std::max({(p[1] - p[0]).squaredNorm(), (p[2] - p[0]).squaredNorm(),
                                                       (p[2] - p[1]).squaredNorm()}));
            if (len > 1e-3 * longest * longest) {
                pl.valid = true;
                pl.normal = n / len;
                pl.offset = pl.normal.dot(p[0]);
            }
            m_piece_planes.push_back(pl);
        }
        if (opt.relevant)
            for (const Triangle3& r : *opt.relevant) m_relevant_boxes.push_back(box_of(r));
    }

    bool covered(const Triangle3& t, int depth) {
        const Box box = box_of(t);
        std::vector<int> near;
        for (int i = 0; i < static_cast<int>(m_pieces.size()); ++i)
            if (box_gap(box, m_piece_boxes[static_cast<size_t>(i)]) <= m_opt.eps) near.push_back(i);
        // Convexity: one piece within eps of all three corners covers t.
        // Tried before the relevance test, which costs more and most often
        // decides nothing (t is usually under an unchanged piece).
        std::array<double, 3> nearest{kInf, kInf, kInf};
        for (int i : near) {
            double worst = 0;
            for (int k = 0; k < 3; ++k) {
                const double d2 = distance2_if_within(t[k], i);
                nearest[k] = std::min(nearest[k], d2);
                worst = std::max(worst, d2);
            }
            if (worst <= m_eps2) return true;
        }
        if (!relevant(t, box)) return true;
        // Several pieces together, by their projections onto t's plane.
        PlaneCover plane(t, m_opt.eps);
        for (int i : near) {
            plane.cut(m_pieces[static_cast<size_t>(i)]);
            if (plane.covered(nullptr)) return true;
        }
        if (m_opt.relevant && plane.covered(m_opt.relevant)) return true;
        // A corner no piece covers is a point of t farther than eps from the
        // union; it only matters if it is a point that must be covered.
        for (int k = 0; k < 3; ++k)
            if (nearest[k] > m_eps2 && point_relevant(t[k])) return false;
        if (depth >= m_opt.max_depth) return lipschitz_bound(t, near);
        const Vec3 ab = 0.5 * (t[0] + t[1]), bc = 0.5 * (t[1] + t[2]), ca = 0.5 * (t[2] + t[0]);
        return covered({t[0], ab, ca}, depth + 1) && covered({ab, t[1], bc}, depth + 1) &&
               covered({ca, bc, t[2]}, depth + 1) && covered({ab, bc, ca}, depth + 1);
    }

private:
    static constexpr double kInf = std::numeric_limits<double>::infinity();

    // The squared distance from p to piece i where it is at most eps², and
    // some value above eps² otherwise: the distance to the piece's plane, a
    // lower bound, spares the exact distance for most far pieces.
    double distance2_if_within(const Vec3& p, int i) const {
        const PiecePlane& pl = m_piece_planes[static_cast<size_t>(i)];
        if (pl.valid) {
            const double h = pl.normal.dot(p) - pl.offset;
            if (h * h > m_eps2) return h * h;
        }
        return squared_distance_to_triangle(p, m_pieces[static_cast<size_t>(i)]);
    }

    bool relevant(const Triangle3& t, const Box& box) const {
        if (!m_opt.relevant) return true;
        for (size_t i = 0; i < m_relevant_boxes.size(); ++i)
            if (box_gap(box, m_relevant_boxes[i]) <= m_opt.eps && !farther_than(t, (*m_opt.relevant)[i], m_opt.eps))
                return true;
        return false;
    }

    bool point_relevant(const Vec3& p) const {
        if (!m_opt.relevant) return true;
        for (const Triangle3& r : *m_opt.relevant)
            if (squared_distance_to_triangle(p, r) <= m_eps2) return true;
        return false;
    }

    // d(x) <= d(c) + |x - c| <= d(c) + R for every x of t (1-Lipschitz).
    bool lipschitz_bound(const Triangle3& t, const std::vector<int>& near) const {
        const Vec3 c = (t[0] + t[1] + t[2]) / 3.0;
        double r = 0;
        for (const Vec3& x : t) r = std::max(r, (x - c).norm());
        if (!(r < m_opt.eps)) return false;
        double d2 = kInf;
        for (int i : near) d2 = std::min(d2, squared_distance_to_triangle(c, m_pieces[static_cast<size_t>(i)]));
        return std::sqrt(d2) + r <= m_opt.eps;
    }

    const std::vector<Triangle3>& m_pieces;
    const CoverOptions& m_opt;
    double m_eps2 = 0;
    struct PiecePlane {
        bool valid = false;
        Vec3 normal = Vec3::Zero();
        double offset = 0.0;
    };

    std::vector<Box> m_piece_boxes, m_relevant_boxes;
    std::vector<PiecePlane> m_piece_planes;
};

}  // namespace

double squared_distance_to_triangle(const Vec3& p, const Triangle3& t) {
    // CGAL's point-triangle distance expects a proper triangle; a degenerate
    // one — or one so thin (width below 1e-15 of its longest edge) that the
    // double kernel's projection onto its plane is unreliable — is taken as
    // the union of its edges, which is at most that width farther.
    const Vec3 e1 = t[1] - t[0], e2 = t[2] - t[0];
    const double longest2 = std::max({e1.squaredNorm(), e2.squaredNorm(), (t[2] - t[1]).squaredNorm()});
    if (!(e1.cross(e2).squaredNorm() > 1e-30 * longest2 * longest2)) {
        double d2 = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) d2 = std::min(d2, squared_point_segment_distance(p, t[k], t[(k + 1) % 3]));
        return d2;
    }
    return CGAL::squared_distance(D(p), DistanceKernel::Triangle_3(D(t[0]), D(t[1]), D(t[2])));
}

bool triangle_within(const Triangle3& t, const std::vector<Triangle3>& pieces, const CoverOptions& opt) {
    if (!(opt.eps >= 0)) return false;
    Cover cover(pieces, opt);
    return cover.covered(t, 0);
}

}  // namespace remesh

// Tet-tet intersection volume by clipping a face-list polyhedron.
#include "geometry/tet_intersection.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace remesh {
namespace {

using Tet = std::array<Vec3, 4>;

double det3(const Vec3& a, const Vec3& b, const Vec3& c) { return a.dot(b.cross(c)); }

/// A face plane of a positively oriented tet with its outward unit normal.
struct FacePlane {
    Vec3 normal;
    std::array<Vec3, 3> corner;

    FacePlane(const Tet& t, int f) {
        for (int i = 0; i < 3; ++i) corner[i] = t[kFaceVertex[f][i]];
        normal = (corner[1] - corner[0]).cross(corner[2] - corner[0]).normalized();
    }

    /// Signed distance (positive outside). The face's own vertices get exactly
    /// zero: shared vertices are the common case and must not be classified
    /// by rounding noise.
    double distance(const Vec3& x) const {
        if (x == corner[0] || x == corner[1] || x == corner[2]) return 0.0;
        return normal.dot(x - corner[0]);
    }
};

/// A convex polyhedron as polygons over a shared vertex array. Faces are
/// listed counter-clockwise seen from outside. Sharing vertex indices makes
/// clipping topologically consistent: each vertex is classified once and
/// each edge is cut once, so the cut segments always chain into closed caps.
struct Polyhedron {
    std::vector<Vec3> verts;
    std::vector<int> corners;          // the faces' vertex ids, concatenated
    std::vector<int> face_start{0};    // face f is corners[face_start[f], face_start[f+1])

    void clear() {
        verts.clear();
        corners.clear();
        face_start.assign(1, 0);
    }
    void reserve() {
        verts.reserve(32);
        corners.reserve(96);
        face_start.reserve(24);
    }
    int faces() const { return static_cast<int>(face_start.size()) - 1; }
    void add_face(const std::vector<int>& ids) {
        corners.insert(corners.end(), ids.begin(), ids.end());
        face_start.push_back(static_cast<int>(corners.size()));
    }
};

/// Scratch buffers of one clipping run (kept across the four planes so the
/// clipper allocates only while warming up).
struct ClipScratch {
    std::vector<signed char> side;      // -1 inside, 0 on the plane, +1 outside
    std::vector<double> dist;
    std::vector<int> remap;             // old vertex -> new vertex, or -1
    std::vector<std::array<int, 3>> cuts;  // (inside vertex, outside vertex, new vertex)
    std::vector<std::array<int, 2>> cap;   // directed cap edges (new ids)
    std::vector<char> cap_used;
    std::vector<int> poly;
    std::vector<char> gap;              // poly[j] -> poly[j+1] replaces clipped-away vertices

    /// Capacities of a tet clipped by four planes (at most 8 faces and 12
    /// vertices when convex), so the common case never reallocates.
    ClipScratch() {
        side.reserve(32);
        dist.reserve(32);
        remap.reserve(32);
        cuts.reserve(32);
        cap.reserve(32);
        cap_used.reserve(32);
        poly.reserve(32);
        gap.reserve(32);
    }
};

enum class Clip { unchanged, clipped, empty };

/// New vertex where edge (inside vertex i, outside vertex o) crosses the plane.
/// Computed from the inside end, once per edge, so both faces of the edge
/// see the same vertex.
int cut_vertex(int i, int o, const Polyhedron& in, Polyhedron& out, ClipScratch& s) {
    for (const auto& c : s.cuts)
        if (c[0] == i && c[1] == o) return c[2];
    const double di = s.dist[i], dout = s.dist[o];
    const double t = std::clamp(di / (di - dout), 0.0, 1.0);
    const int id = static_cast<int>(out.verts.size());
    out.verts.push_back(in.verts[i] + t * (in.verts[o] - in.verts[i]));
    s.cuts.push_back({i, o, id});
    return id;
}

/// Sutherland-Hodgman on one face. Emits the kept polygon (if it has an
/// area) and records, reversed, every edge that replaces a run of outside
/// vertices: those edges lie on the plane and bound the cap.
void clip_face(const int* c, int m, const Polyhedron& in, Polyhedron& out, ClipScratch& s) {
    int k0 = 0;
    while (k0 < m && s.side[c[k0]] > 0) ++k0;
    if (k0 == m) return;  // wholly outside: none of its edges lies on the plane
    s.poly.clear();
    s.gap.clear();
    for (int step = 0; step < m; ++step) {
        const int v = c[(k0 + step) % m], w = c[(k0 + step + 1) % m];
        if (s.side[v] <= 0) {
            s.poly.push_back(s.remap[v]);
            s.gap.push_back(0);
        } else {
            s.gap.back() = 1;  // starting at a kept vertex, there is always a back()
        }
        if (s.side[v] * s.side[w] < 0) {
            const bool v_in = s.side[v] < 0;
            s.poly.push_back(cut_vertex(v_in ? v : w, v_in ? w : v, in, out, s));
            s.gap.push_back(0);
        }
    }
    const int n = static_cast<int>(s.poly.size());
    for (int j = 0; j < n; ++j) {
        const int u = s.poly[j], w = s.poly[(j + 1) % n];
        if (s.gap[j] && u != w) s.cap.push_back({w, u});
    }
    if (n >= 3) out.add_face(s.poly);
}

/// Chains the cap edges into closed polygons and adds them as faces. With
/// consistent classification every vertex has as many cap edges in as out,
/// so the walk always closes; near-degenerate inputs may give several loops
/// (each one a face) or two-edge loops without area (dropped).
void add_caps(Polyhedron& out, ClipScratch& s) {
    const int n = static_cast<int>(s.cap.size());
    s.cap_used.assign(n, 0);
    for (int e = 0; e < n; ++e) {
        if (s.cap_used[e]) continue;
        s.cap_used[e] = 1;
        s.poly.clear();
        s.poly.push_back(s.cap[e][0]);
        int cur = s.cap[e][1];
        while (cur != s.poly.front()) {
            int next = -1;
            for (int k = 0; k < n && next < 0; ++k)
                if (!s.cap_used[k] && s.cap[k][0] == cur) next = k;
            if (next < 0) break;  // cannot happen with consistent input; close as is
            s.cap_used[next] = 1;
            s.poly.push_back(cur);
            cur = s.cap[next][1];
        }
        if (s.poly.size() >= 3) out.add_face(s.poly);
    }
}

/// Keeps the part of `in` on the inner side of the plane.
Clip clip(const Polyhedron& in, const FacePlane& plane, double tol, Polyhedron& out, ClipScratch& s) {
    const int n = static_cast<int>(in.verts.size());
    s.side.resize(n);
    s.dist.resize(n);
    int outside = 0, inside = 0;
    for (int i = 0; i < n; ++i) {
        double d = plane.distance(in.verts[i]);
        if (std::abs(d) <= tol) d = 0.0;  // on the plane: never cut into a sliver
        s.dist[i] = d;
        s.side[i] = static_cast<signed char>((d > 0) - (d < 0));
        outside += d > 0;
        inside += d < 0;
    }
    if (outside == 0) return Clip::unchanged;
    if (inside == 0) return Clip::empty;
    out.clear();
    s.remap.assign(n, -1);
    for (int i = 0; i < n; ++i)
        if (s.side[i] <= 0) {
            s.remap[i] = static_cast<int>(out.verts.size());
            out.verts.push_back(in.verts[i]);
        }
    s.cuts.clear();
    s.cap.clear();
    for (int f = 0; f < in.faces(); ++f)
        clip_face(&in.corners[in.face_start[f]], in.face_start[f + 1] - in.face_start[f], in, out, s);
    add_caps(out, s);
    return out.faces() >= 4 ? Clip::clipped : Clip::empty;
}

/// Volume by the divergence theorem: the sum of the cones from a reference
/// point (the vertex mean, close to the polyhedron) over the fanned faces.
double volume(const Polyhedron& p) {
    Vec3 ref = Vec3::Zero();
    for (const Vec3& v : p.verts) ref += v;
    ref /= static_cast<double>(p.verts.size());
    double six_v = 0.0;
    for (int f = 0; f < p.faces(); ++f) {
        const int* c = &p.corners[p.face_start[f]];
        const int m = p.face_start[f + 1] - p.face_start[f];
        const Vec3 p0 = p.verts[c[0]] - ref;
        for (int k = 1; k + 1 < m; ++k) six_v += det3(p0, p.verts[c[k]] - ref, p.verts[c[k + 1]] - ref);
    }
    return six_v / 6.0;
}

Polyhedron polyhedron_of(const Tet& t) {
    Polyhedron p;
    p.verts.assign(t.begin(), t.end());
    for (const auto& f : kFaceVertex) p.add_face({f[0], f[1], f[2]});
    return p;
}

bool boxes_overlap(const Tet& a, const Tet& b) {
    for (int k = 0; k < 3; ++k) {
        double alo = a[0][k], ahi = alo, blo = b[0][k], bhi = blo;
        for (int i = 1; i < 4; ++i) {
            alo = std::min(alo, a[i][k]);
            ahi = std::max(ahi, a[i][k]);
            blo = std::min(blo, b[i][k]);
            bhi = std::max(bhi, b[i][k]);
        }
        if (ahi <= blo || bhi <= alo) return false;  // touching boxes share no volume either
    }
    return true;
}

/// `t` relative to `origin`, positively oriented (`sign` from orient3d).
Tet local_positive(const Tet& t, const Vec3& origin, int sign) {
    Tet r;
    for (int i = 0; i < 4; ++i) r[i] = t[i] - origin;
    if (sign < 0) std::swap(r[0], r[1]);
    return r;
}

/// How the vertices of `t` lie relative to the face planes of the other tet.
enum class Relation { separated, contained, crossing };

Relation relate(const std::array<FacePlane, 4>& planes, const Tet& t, double tol) {
    bool contained = true;
    for (const FacePlane& plane : planes) {
        bool all_outside = true;
        for (const Vec3& v : t) {
            const double d = plane.distance(v);
            all_outside = all_outside && d >= -tol;
            contained = contained && d <= tol;
        }
        if (all_outside) return Relation::separated;
    }
    return contained ? Relation::contained : Relation::crossing;
}

/// Lexicographic order on the twelve coordinates (a deterministic tie-break).
bool coordinates_less(const Tet& a, const Tet& b) {
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 3; ++k)
            if (a[i][k] != b[i][k]) return a[i][k] < b[i][k];
    return false;
}

std::array<FacePlane, 4> face_planes(const Tet& t) {
    return {FacePlane(t, 0), FacePlane(t, 1), FacePlane(t, 2), FacePlane(t, 3)};
}

/// Volume of b clipped by a (both positive, in local coordinates).
double clipped_volume(const Tet& a, const Tet& b) {
    const double va = det3(a[1] - a[0], a[2] - a[0], a[3] - a[0]) / 6.0;
    const double vb = det3(b[1] - b[0], b[2] - b[0], b[3] - b[0]) / 6.0;
    if (!(va > 0.0 && vb > 0.0)) return 0.0;  // degenerate in floating point
    double extent = 0.0;
    for (int i = 0; i < 4; ++i) extent = std::max({extent, a[i].lpNorm<Eigen::Infinity>(), b[i].lpNorm<Eigen::Infinity>()});
    const double tol = kTetPlaneTolerance * extent;

    const std::array<FacePlane, 4> planes_a = face_planes(a), planes_b = face_planes(b);
    const Relation b_to_a = relate(planes_a, b, tol);
    if (b_to_a == Relation::separated) return 0.0;
    const Relation a_to_b = relate(planes_b, a, tol);
    if (a_to_b == Relation::separated) return 0.0;
    if (b_to_a == Relation::contained) return vb;
    if (a_to_b == Relation::contained) return va;

    Polyhedron cur = polyhedron_of(b), next;
    cur.reserve();
    next.reserve();
    ClipScratch scratch;
    for (const FacePlane& plane : planes_a) {
        const Clip r = clip(cur, plane, tol, next, scratch);
        if (r == Clip::empty) return 0.0;
        if (r == Clip::clipped) std::swap(cur, next);
    }
    return std::clamp(volume(cur), 0.0, std::min(va, vb));
}

}  // namespace

double tet_signed_volume(const std::array<Vec3, 4>& t) {
    return det3(t[1] - t[0], t[2] - t[0], t[3] - t[0]) / 6.0;
}

double tet_intersection_volume(const std::array<Vec3, 4>& a_in, const std::array<Vec3, 4>& b_in) {
    if (!boxes_overlap(a_in, b_in)) return 0.0;
    const int sa = orient3d(a_in[0], a_in[1], a_in[2], a_in[3]);
    const int sb = orient3d(b_in[0], b_in[1], b_in[2], b_in[3]);
    if (sa == 0 || sb == 0) return 0.0;
    // The smaller tet is clipped by the larger one's planes: a sliver's
    // nearly parallel faces would otherwise cut thin wedges out of the other
    // tet with noisy vertices (measured: relative error ~1e-3 instead of
    // ~1e-6 for a sliver of volume 1e-12 in a unit mesh), while its own exact
    // vertices are cut transversally. Ties are broken by the coordinates, so
    // the result is exactly symmetric.
    const double va = std::abs(tet_signed_volume(a_in)), vb = std::abs(tet_signed_volume(b_in));
    const bool swap_roles = va < vb || (va == vb && coordinates_less(a_in, b_in));
    const Tet& big = swap_roles ? b_in : a_in;
    const Tet& small = swap_roles ? a_in : b_in;
    // Local coordinates: the subtraction is exact for points near big[0].
    return clipped_volume(local_positive(big, big[0], swap_roles ? sb : sa),
                          local_positive(small, big[0], swap_roles ? sa : sb));
}

std::array<double, 4> barycentric_coordinates(const std::array<Vec3, 4>& t, const Vec3& p) {
    // Sub-volumes from the edge vectors at p (exact differences for nearby
    // points); V_i is the volume of t with vertex i replaced by p.
    const Vec3 e0 = t[0] - p, e1 = t[1] - p, e2 = t[2] - p, e3 = t[3] - p;
    const std::array<double, 4> v = {det3(e1, e2, e3), -det3(e0, e2, e3), det3(e0, e1, e3), -det3(e0, e1, e2)};
    const double sum = (v[0] + v[1]) + (v[2] + v[3]);
    if (sum == 0.0 || !std::isfinite(sum))
        throw std::invalid_argument("barycentric_coordinates: degenerate or non-finite tet");
    return {v[0] / sum, v[1] / sum, v[2] / sum, v[3] / sum};
}

}  // namespace remesh

// Edge removal by Klincsek's dynamic program (§3.1.1), flat boundary edge
// removal, and the helpers shared by the topological operations.
#include "ops/edge_removal.hpp"

#include "ops/surface_bound.hpp"
#include "size/size_limits.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace remesh {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kPosInf = std::numeric_limits<double>::infinity();

// (lc, ld) for every (la, lb), la != lb: the two other local indices, ordered
// so that (la, lb, lc, ld) is an even permutation of (0, 1, 2, 3), worked out
// at compile time: other_pair runs for every tet of every edge ring walked.
struct OtherPairs {
    int v[4][4][2];
};
constexpr OtherPairs make_other_pairs() {
    OtherPairs t{};
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
            if (a == b) continue;
            int o[2] = {0, 0}, k = 0;
            for (int i = 0; i < 4; ++i)
                if (i != a && i != b) o[k++] = i;
            const int p[4] = {a, b, o[0], o[1]};
            int inversions = 0;
            for (int i = 0; i < 4; ++i)
                for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
            t.v[a][b][0] = inversions % 2 ? o[1] : o[0];
            t.v[a][b][1] = inversions % 2 ? o[0] : o[1];
        }
    return t;
}
constexpr OtherPairs kOtherPairs = make_other_pairs();

// Local indices (lc, ld) of the two vertices of t other than a and b, ordered
// so that orient3d(a, b, c, d) > 0 (t is positively oriented).
void other_pair(const TetMesh& mesh, TetId t, VertexId a, VertexId b, int& lc, int& ld) {
    const int la = mesh.local_index(t, a), lb = mesh.local_index(t, b);
    lc = kOtherPairs.v[la][lb][0];
    ld = kOtherPairs.v[la][lb][1];
}

// Value of triangle (r_i, r_j, r_k), i < j < k, in the DP: the worse of its two
// tets, or -inf if one is not positively oriented or not above the threshold.
double triangle_value(const std::vector<Vec3>& r, int i, int j, int k, const Vec3& a, const Vec3& b,
                      const QualityOptions& q, double threshold) {
    const double qb = tet_quality(q, r[i], r[j], r[k], b);
    if (!(qb > threshold)) return kNegInf;
    const double qa = tet_quality(q, r[i], r[k], r[j], a);
    if (!(qa > threshold)) return kNegInf;
    if (orient3d(r[i], r[j], r[k], b) <= 0 || orient3d(r[i], r[k], r[j], a) <= 0) return kNegInf;
    return std::min(qa, qb);
}

// Walks the split table of the DP to list the triangles of the optimum.
void collect_triangles(const std::vector<int>& split, int n, RingTriangulation& out) {
    std::vector<std::pair<int, int>> stack{{0, n - 1}};
    while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        if (j - i < 2) continue;
        const int k = split[i * n + j];
        out.triangles.push_back({i, k, j});
        stack.push_back({i, k});
        stack.push_back({k, j});
    }
}

}  // namespace

// §3.1.1, Klincsek [31]: Q(i,j) is the best worst-quality over triangulations
// of the sub-polygon r_i..r_j (with chord r_i r_j); Q(i,i+1) = +inf and
// Q(i,j) = max_{i<k<j} min(Q(i,k), Q(k,j), value(i,k,j)). The answer is
// Q(0,n-1): every triangulation of the closed polygon has one triangle on the
// polygon edge (n-1, 0).
RingTriangulation optimal_ring_triangulation(const std::vector<Vec3>& ring, const Vec3& a, const Vec3& b,
                                             const QualityOptions& q, double threshold,
                                             const std::vector<char>* chord_allowed) {
    RingTriangulation out;
    const int n = static_cast<int>(ring.size());
    if (n < 3) return out;
    std::vector<double> Q(static_cast<size_t>(n) * n, kNegInf);
    std::vector<int> split(static_cast<size_t>(n) * n, -1);
    for (int i = 0; i + 1 < n; ++i) Q[i * n + i + 1] = kPosInf;
    for (int len = 2; len < n; ++len)
        for (int i = 0; i + len < n; ++i) {
            const int j = i + len;
            double best = kNegInf;
            for (int k = i + 1; k < j; ++k) {
                double v = std::min(Q[i * n + k], Q[k * n + j]);
                if (v <= best) continue;  // cannot beat the best split: skip the geometry
                v = std::min(v, triangle_value(ring, i, k, j, a, b, q, threshold));
                if (v > best) {
                    best = v;
                    split[i * n + j] = k;
                }
            }
            // A forbidden chord (i, j) bounds only this sub-polygon: drop it.
            if (chord_allowed && !(*chord_allowed)[i * n + j] && !(i == 0 && j == n - 1)) best = kNegInf;
            Q[i * n + j] = best;
        }
    out.quality = Q[n - 1];
    if (out.valid()) collect_triangles(split, n, out);
    return out;
}

namespace detail {

void ring_from_tet(const TetMesh& mesh, TetId t0, VertexId a, VertexId b, EdgeRing& out) {
    out.a = a;
    out.b = b;
    out.tets.clear();
    out.ring.clear();
    out.boundary = false;
    // Tet (a,b,c,d) with orient(a,b,c,d) > 0: the next tet around ab is across
    // face abd (opposite c), the previous one across abc (opposite d).
    TetId start = t0;
    for (;;) {
        int lc, ld;
        other_pair(mesh, start, a, b, lc, ld);
        const TetId prev = mesh.neighbor(start, ld);
        if (prev == kNone) {
            out.boundary = true;
            break;
        }
        start = prev;
        if (start == t0) break;
    }
    TetId t = start;
    for (;;) {
        int lc, ld;
        other_pair(mesh, t, a, b, lc, ld);
        out.tets.push_back(t);
        out.ring.push_back(mesh.tet(t)[lc]);
        const TetId next = mesh.neighbor(t, lc);
        if (next == kNone) {
            out.ring.push_back(mesh.tet(t)[ld]);
            break;
        }
        t = next;
        if (t == start) break;
    }
}

bool flat_boundary_ring(const TetMesh& mesh, const EdgeRing& ring, double fold_angle) {
    const size_t m = ring.tets.size();
    if (!ring.boundary || m < 2) return false;
    // Boundary face (a,b,r_0) of the first tet is opposite r_1; face (a,b,r_m)
    // of the last tet is opposite r_{m-1}.
    const TetId t0 = ring.tets.front(), t1 = ring.tets.back();
    const int f0 = mesh.local_index(t0, ring.ring[1]);
    const int f1 = mesh.local_index(t1, ring.ring[m - 1]);
    if (!mesh.is_boundary_face(t0, f0) || !mesh.is_boundary_face(t1, f1)) return false;
    if (mesh.face_marker(t0, f0) != mesh.face_marker(t1, f1)) return false;
    const Vec3 &pa = mesh.point(ring.a), &pb = mesh.point(ring.b);
    const Vec3 &r0 = mesh.point(ring.ring.front()), &rm = mesh.point(ring.ring.back());
    // Exactly coplanar, and r_0, r_m on opposite sides of line ab: 180°.
    if (orient3d(pa, pb, r0, rm) == 0) return coplanar_side(pa, pb, r0, rm) < 0;
    if (!(fold_angle > 0.0)) return false;
    // A surface the boundary mode lets move (a deforming body's curved faces,
    // whose triangles a shearing motion stretches and only flips can follow):
    // the two faces may fold by up to fold_angle at ab. The fold is π minus
    // the angle between the directions from line ab to r_0 and to r_m.
    const Vec3 u = (pb - pa).normalized();
    const Vec3 w0 = (r0 - pa) - (r0 - pa).dot(u) * u, wm = (rm - pa) - (rm - pa).dot(u) * u;
    const double n0 = w0.norm(), nm = wm.norm();
    if (!(n0 > 0.0 && nm > 0.0)) return false;
    const double cos_angle = std::clamp(w0.dot(wm) / (n0 * nm), -1.0, 1.0);
    if (M_PI - std::acos(cos_angle) > fold_angle) return false;
    // The new boundary edge r_0 r_m must not exist yet: on a folded surface
    // (a concave corner, two sheets close together) it can, and the flip
    // would leave an edge on four boundary faces.
    return mesh.find_edge_tet(ring.ring.front(), ring.ring.back()) == kNone;
}

bool boundary_ring_flippable(const TetMesh& mesh, const EdgeRing& ring, const OpContext& ctx) {
    if (!flat_boundary_ring(mesh, ring, 0.0)) {
        if (!flat_boundary_ring(mesh, ring, ctx.boundary_fold_angle)) return false;
        if (ctx.surface_bound && mesh.vertex_data(ring.a).kind != VertexKind::facet &&
            mesh.vertex_data(ring.b).kind != VertexKind::facet)
            return false;
    }
    return true;
}

bool same_label(const TetMesh& mesh, const std::vector<TetId>& tets) {
    for (TetId t : tets)
        if (mesh.tet_label(t) != mesh.tet_label(tets.front())) return false;
    return true;
}

bool apply_replacement(TetMesh& mesh, const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                       const OpContext& ctx, OpOutcome& out) {
    if (ctx.size_limits && !replacement_within_limits(mesh, *ctx.size_limits, old_tets, new_tets)) {
        ctx.size_limits->count_rejection();
        out = OpOutcome{};
        return false;
    }
    const double spire_ref = spire_reference(mesh, old_tets, ctx);
    const SurfaceSnapshot surface = surface_snapshot(mesh, old_tets, ctx);
    const Checkpoint cp = mesh.checkpoint();
    std::vector<TetId> created;
    if (!try_replace_tets(mesh, old_tets, new_tets, created, ctx)) {
        mesh.rollback(cp);
        out = OpOutcome{};
        return false;
    }
    if (!spire_guard_holds(mesh, created, spire_ref, ctx) || !surface_bound_holds(mesh, created, surface, ctx) ||
        (ctx.accept && !ctx.accept(mesh, created))) {
        mesh.rollback(cp);
        out = OpOutcome{};
        return false;
    }
    mesh.commit(cp);
    out.changed = true;
    out.removed = old_tets;
    out.created = std::move(created);
    return true;
}

OpOutcome remove_edge_ring(TetMesh& mesh, const EdgeRing& ring, const OpContext& ctx, OpKind kind) {
    OpTimer timer(ctx, kind);
    OpOutcome out;
    if (!same_label(mesh, ring.tets)) return out;  // an interface edge between regions
    const double old_worst = worst_quality(mesh, ring.tets, ctx.quality);
    const double threshold = ctx.require_improvement ? old_worst : kNegInf;
    std::vector<Vec3> pts;
    pts.reserve(ring.ring.size());
    for (VertexId v : ring.ring) pts.push_back(mesh.point(v));
    // Size limits (§6.2): the chords are the only edges edge removal creates;
    // forbid the out-of-range ones inside the DP so that the best size-valid
    // triangulation is found.
    std::vector<char> allowed;
    if (ctx.size_limits) {
        const int n = static_cast<int>(pts.size());
        allowed.assign(static_cast<size_t>(n) * n, 1);
        bool any = false;
        // The chords must stay within the bounds of the tets around ab
        // (size_limits.hpp).
        const SizeBounds bounds = neighbourhood_bounds(mesh, *ctx.size_limits, ring.tets);
        for (int i = 0; i < n; ++i)
            for (int j = i + 2; j < n; ++j) {
                if (!ring.boundary && i == 0 && j == n - 1) continue;  // a side of the closed ring
                allowed[i * n + j] = bounds.within(ctx.size_limits->ratio(pts[i], pts[j]));
                any = any || !allowed[i * n + j];
            }
        // An open ring (flat boundary edge) is closed by the new chord r_0 r_m.
        if (ring.boundary && !allowed[n - 1]) {
            ctx.size_limits->count_rejection();
            return out;
        }
        if (!any) allowed.clear();
    }
    const RingTriangulation tri = optimal_ring_triangulation(pts, mesh.point(ring.a), mesh.point(ring.b), ctx.quality,
                                                             threshold, allowed.empty() ? nullptr : &allowed);
    if (!tri.valid()) return out;
    std::vector<TetVertices> new_tets;
    new_tets.reserve(tri.triangles.size() * 2);
    for (const auto& t : tri.triangles) {
        const VertexId ri = ring.ring[t[0]], rj = ring.ring[t[1]], rk = ring.ring[t[2]];
        new_tets.push_back({ri, rj, rk, ring.b});
        new_tets.push_back({ri, rk, rj, ring.a});
    }
    if (apply_replacement(mesh, ring.tets, new_tets, ctx, out)) timer.success();
    return out;
}

}  // namespace detail

OpOutcome remove_edge(TetMesh& mesh, TetId t, VertexId a, VertexId b, const OpContext& ctx,
                      const EdgeRemovalOptions& opt) {
    if (a == b || mesh.local_index(t, a) < 0 || mesh.local_index(t, b) < 0) return {};
    EdgeRing ring;
    detail::ring_from_tet(mesh, t, a, b, ring);
    const int m = static_cast<int>(ring.tets.size());
    if (ring.boundary) {
        if (!opt.boundary || !detail::boundary_ring_flippable(mesh, ring, ctx)) return {};
    } else if (!opt.interior) {
        return {};
    }
    if (m > opt.max_ring) {
        if (ctx.stats) ++ctx.stats->ring_limit_hits;
        return {};
    }
    return detail::remove_edge_ring(mesh, ring, ctx,
                                    ring.boundary ? OpKind::boundary_edge_removal : OpKind::edge_removal);
}

OpOutcome remove_edge(TetMesh& mesh, VertexId a, VertexId b, const OpContext& ctx, const EdgeRemovalOptions& opt) {
    const TetId t = mesh.find_edge_tet(a, b);
    if (t == kNone) return {};
    return remove_edge(mesh, t, a, b, ctx, opt);
}

}  // namespace remesh

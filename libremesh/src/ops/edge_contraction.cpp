// Edge contraction, §3.3.
#include "ops/edge_contraction.hpp"

#include "ops/link_condition.hpp"
#include "ops/surface_bound.hpp"
#include "size/size_limits.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace remesh {

namespace {

// All boundary faces at r carry one marker: merging r then moves no border
// between surface patches.
bool on_one_patch(const TetMesh& m, VertexId r) {
    std::vector<TetId> star;
    m.vertex_star(r, star);
    int marker = 0;
    bool seen = false;
    for (TetId t : star)
        for (int f = 0; f < 4; ++f) {
            if (f == m.local_index(t, r) || !m.is_boundary_face(t, f)) continue;
            if (seen && m.face_marker(t, f) != marker) return false;
            marker = m.face_marker(t, f);
            seen = true;
        }
    return true;
}

// May r be removed into s? §3.3's boundary rules keep the domain exactly
// (the constrained mode). Under quadric smoothing §3.3 forbids contracting
// two boundary vertices; we allow it on one surface patch and let the
// merged vertex's quadric decide, as it decides a quadric move
// (quadric_merge_acceptable): a thin tip whose faces fold by nearly 180°
// can be neither smoothed (every direction leaves a face plane) nor
// flipped, and its tets stay out of bounds for ever otherwise.
bool boundary_rules_allow(const TetMesh& m, VertexId s, VertexId r, BoundaryMode mode, const SurfaceBound* bound) {
    const VertexData& dr = m.vertex_data(r);
    const VertexData& ds = m.vertex_data(s);
    if (dr.fixed) return false;
    if (dr.kind == VertexKind::interior) return true;
    if (ds.kind == VertexKind::interior || mode == BoundaryMode::fixed) return false;
    if (mode == BoundaryMode::quadric) return on_one_patch(m, r);
    if (dr.kind == VertexKind::corner) return false;
    // Hausdorff mode: a facet vertex of a curved patch (on no feature edge)
    // may go into any boundary neighbour; the surface bound decides.
    if (mode == BoundaryMode::hausdorff && dr.kind == VertexKind::facet) return true;
    const Vec3 e = m.point(s) - m.point(r);
    const double len = e.norm();
    if (dr.kind == VertexKind::facet) return std::abs(dr.dir.dot(e)) <= 1e-12 * len;
    // Hausdorff mode, a segment vertex: into either end of its two feature
    // edges, and the feature lines' test decides (try_contract). Where the
    // line bends, the new edge (a, s) turns the edges at both ends, which
    // at a corner must keep their directions (setup_vertex in smoothing.cpp
    // says why).
    if (mode == BoundaryMode::hausdorff) {
        std::vector<TetId> star;
        m.vertex_star(r, star);
        VertexId a = kNone, b = kNone;
        if (!feature_neighbors(m, r, star, bound, a, b) || (s != a && s != b)) return false;
        const VertexId other = s == a ? b : a;
        const bool bent = !(dr.dir.norm() > 0.5);
        return !bent || (ds.kind != VertexKind::corner && m.vertex_data(other).kind != VertexKind::corner);
    }
    // Segment: slide along the ridge line only.
    return (ds.kind == VertexKind::segment || ds.kind == VertexKind::corner) && dr.dir.cross(e).norm() <= 1e-12 * len;
}

double total_volume(const TetMesh& m, const std::vector<TetId>& tets) {
    double v = 0;
    for (TetId t : tets) v += m.volume(t);
    return v;
}

OpOutcome try_contract(TetMesh& m, VertexId s, VertexId r, const ContractionOptions& opt, const OpContext& ctx) {
    OpOutcome out;

    std::vector<TetId> star_r, star_s;
    m.vertex_star(r, star_r);
    m.vertex_star(s, star_s);
    // New tets: r replaced by s in every tet of r's star that does not contain s.
    std::vector<TetVertices> fresh;
    for (TetId t : star_r) {
        if (m.local_index(t, s) >= 0) continue;
        TetVertices v = m.tet(t);
        v[m.local_index(t, r)] = s;
        if (!positively_oriented(m, v)) return out;
        fresh.push_back(v);
    }
    if (!link_condition_holds(m, s, r)) return out;
    std::vector<TetId> before = star_r;
    before.insert(before.end(), star_s.begin(), star_s.end());
    std::sort(before.begin(), before.end());
    before.erase(std::unique(before.begin(), before.end()), before.end());
    const double q_before = worst_quality(m, before, ctx.quality);
    const double vol_before = total_volume(m, star_r);
    SizeBounds bounds;  // size limits: N = the edges of both stars
    VertexEdgeSnapshot edges_before;  // ... and the edges at s before
    if (ctx.size_limits) {
        // Contraction coarsens: only the removal of a too-short edge may
        // create edges as extreme as its neighbourhood's; any other must
        // create edges strictly within [s, l] (size/size_limits.hpp).
        const double rho = ctx.size_limits->ratio(m.point(s), m.point(r));
        bounds = rho < ctx.size_limits->shortest ? neighbourhood_bounds(m, *ctx.size_limits, before)
                                                 : SizeBounds{ctx.size_limits->shortest, ctx.size_limits->longest};
        edges_before.take(m, s);
    }

    const double spire_ref = spire_reference(m, before, ctx);
    const SurfaceSnapshot surface = surface_snapshot(m, before, ctx);
    // A segment vertex contracted into its feature neighbour s: the feature
    // line (a, r), (r, s) becomes (a, s).
    std::vector<Segment3> line_before, line_after, line_ring;
    if (ctx.surface_bound && m.vertex_data(r).kind == VertexKind::segment) {
        VertexId a = kNone, b = kNone;
        if (!feature_neighbors(m, r, star_r, ctx.surface_bound, a, b) || (s != a && s != b)) return out;
        const VertexId other = s == a ? b : a;
        line_before = {{m.point(other), m.point(r)}, {m.point(r), m.point(s)}};
        line_after = {{m.point(other), m.point(s)}};
        feature_ring(m, other, r, ctx.surface_bound, line_ring);
        feature_ring(m, s, r, ctx.surface_bound, line_ring);
    }
    Checkpoint cp = m.checkpoint();
    std::vector<TetId> created;
    if (!try_replace_tets(m, star_r, fresh, created, ctx)) {
        m.rollback(cp);
        return out;
    }
    // A quadric merge (boundary_rules_allow) changes the surface; its
    // quadric error below bounds the change instead of this guard.
    const bool quadric_merge = m.is_boundary_vertex(r) && opt.smoothing.boundary == BoundaryMode::quadric;
    if (m.is_boundary_vertex(r) && !ctx.surface_bound && !quadric_merge) {
        // Guard: the region covered must not change (flat boundary rules;
        // in the hausdorff mode the surface bound replaces it).
        if (std::abs(total_volume(m, created) - vol_before) > 1e-12 * std::abs(vol_before)) {
            m.rollback(cp);
            return out;
        }
    }
    VertexData ds = m.vertex_data(s);
    ds.quadric += m.vertex_data(r).quadric;
    m.set_vertex_data(s, ds);
    m.remove_vertex(r);
    if (ctx.surface_bound) {
        // The contraction's own change of the surface; the smoothing below
        // checks its move itself.
        std::vector<TetId> merged;
        m.vertex_star(s, merged);
        if (!surface_bound_holds(m, merged, surface, ctx) || !feature_lines_hold(line_before, line_after, line_ring, ctx)) {
            m.rollback(cp);
            return out;
        }
    }
    if (opt.smooth_merged_vertex) {
        OpContext inner = ctx;
        inner.require_improvement = true;  // smoothing itself only ever improves
        smooth_vertex(m, s, opt.smoothing, inner);
    }
    m.vertex_star(s, star_s);
    double q_after = worst_quality(m, star_s, ctx.quality);
    // §3.2.5's trade-off: the merged vertex, with the sum of both quadrics,
    // counts as one more element of the max-min, with its vertex quality
    // α − β·Q(x)/l² — the term quadric smoothing weighs a move by. Merging a
    // vertex across a fold (a cube's corner into its neighbour) costs far
    // more than any tet gains.
    if (quadric_merge) q_after = std::min(q_after, quadric_vertex_quality(m, s, m.point(s), opt.smoothing));
    // Quality-insensitive contraction (size control, §6.3) still refuses
    // tets that are degenerate in floating point.
    bool ok = ctx.require_improvement ? q_after > q_before
                                      : q_after > 0 && q_after >= std::min(q_before, opt.insensitive_floor);
    if (ok && ctx.size_limits && !vertex_edges_within_limits(m, *ctx.size_limits, s, edges_before, bounds)) {
        ctx.size_limits->count_rejection();
        ok = false;
    }
    ok = ok && spire_guard_holds(m, star_s, spire_ref, ctx) && (!ctx.accept || ctx.accept(m, star_s));
    if (!ok) {
        m.rollback(cp);
        return out;
    }
    m.commit(cp);
    out.changed = true;
    out.removed = std::move(star_r);
    out.created = std::move(star_s);
    return out;
}

}  // namespace

OpOutcome contract_edge(TetMesh& mesh, VertexId a, VertexId b, const ContractionOptions& opt, const OpContext& ctx) {
    const auto t0 = std::chrono::steady_clock::now();
    OpOutcome out;
    if (mesh.find_edge_tet(a, b) != kNone) {
        const BoundaryMode mode = opt.smoothing.boundary;
        // Try keeping a (removing b), then keeping b.
        for (auto [s, r] : {std::pair{a, b}, std::pair{b, a}}) {
            if (!boundary_rules_allow(mesh, s, r, mode, ctx.surface_bound)) continue;
            out = try_contract(mesh, s, r, opt, ctx);
            if (out.changed) break;
        }
    }
    if (ctx.stats) {
        auto& c = (*ctx.stats)[OpKind::contraction];
        ++c.attempts;
        c.successes += out.changed;
        c.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return out;
}

OpOutcome contract_edge_onto(TetMesh& mesh, VertexId keep, VertexId remove, const ContractionOptions& opt,
                             const OpContext& ctx) {
    const auto t0 = std::chrono::steady_clock::now();
    OpOutcome out;
    if (keep != remove && mesh.vertex_alive(keep) && mesh.vertex_alive(remove) &&
        mesh.find_edge_tet(keep, remove) != kNone && boundary_rules_allow(mesh, keep, remove, opt.smoothing.boundary, ctx.surface_bound))
        out = try_contract(mesh, keep, remove, opt, ctx);
    if (ctx.stats) {
        auto& c = (*ctx.stats)[OpKind::contraction];
        ++c.attempts;
        c.successes += out.changed;
        c.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    return out;
}

}  // namespace remesh

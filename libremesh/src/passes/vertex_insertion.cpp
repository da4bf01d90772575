// Vertex insertion, §3.4 and §4.2.4.
#include "passes/vertex_insertion.hpp"

#include "ops/edge_removal.hpp"
#include "ops/surface_bound.hpp"
#include "passes/smoothing_pass.hpp"
#include "passes/speculative_rounds.hpp"
#include "size/size_limits.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace remesh {

namespace {

void keep_alive(const TetMesh& m, std::vector<TetId>& k) {
    std::sort(k.begin(), k.end());
    k.erase(std::unique(k.begin(), k.end()), k.end());
    k.erase(std::remove_if(k.begin(), k.end(), [&](TetId t) { return !m.tet_alive(t); }), k.end());
}

// §4.2.4: a new boundary vertex gets its kind from its new boundary faces and
// a quadric built from those faces with every vertex at its home position.
void setup_boundary_vertex(TetMesh& m, VertexId v, const Vec3& home, const ClassificationOptions& bo) {
    VertexData d;
    d.kind = classify_vertex(m, v, d.dir, bo);
    d.home = home;
    std::vector<TetId> star;
    m.vertex_star(v, star);
    for (TetId t : star)
        for (int f = 0; f < 4; ++f)
            if (m.tet(t)[f] != v && m.is_boundary_face(t, f)) {
                auto fv = m.face_vertices(t, f);
                Vec3 x[3];
                for (int i = 0; i < 3; ++i) x[i] = fv[i] == v ? home : m.vertex_data(fv[i]).home;
                d.quadric += triangle_plane_quadric(x[0], x[1], x[2]);
            }
    m.set_vertex_data(v, d);
}

// ImproveCavity, Listing 3.2. Returns q_K, the worst quality in K.
// Deviation for speed: the smoothing passes smooth only the vertices of tets
// of K that are not yet clearly better than q_target (the worst deleted tet,
// which decides success, §3.4.3); smoothing the others cannot make the
// insertion succeed, and the schedule's global smoothing passes follow anyway.
double improve_cavity(TetMesh& m, VertexId p, std::vector<TetId>& K, double q_target, const InsertionOptions& opt,
                      const OpContext& outer) {
    // Cavity improvement is hill climbing even when the insertion itself is
    // quality-insensitive (size control, Listing 6.2).
    OpContext ctx = outer;
    ctx.require_improvement = true;
    int attempts = opt.improve_attempts;
    double qk = 0, qk2 = worst_quality(m, K, ctx.quality);
    do {
        qk = qk2;
        if (opt.smooth_cavity) {
            OpOutcome s = smooth_vertex(m, p, opt.smoothing, ctx);
            if (s.changed) K.insert(K.end(), s.created.begin(), s.created.end());
        }
        keep_alive(m, K);
        K = topological_pass(m, K, ctx, opt.topological);
        keep_alive(m, K);
        qk2 = worst_quality(m, K, ctx.quality);
    } while (--attempts > 0 && qk2 > qk);
    if (!opt.smooth_cavity) return qk2;
    // Deviation for speed: the smoothing phase rarely lifts a cavity from far
    // below the target to above it, and it is most of an attempt's cost
    // (cube1k, lshape: of the attempts below 0.75 q_target here, ~1 in 700
    // succeeded — about 3 % of all successes — while they were ~half the failures).
    // Not under size limits: there insertion is what balances the schedule's
    // contractions, and cutting it short let keep-sizes coarsen a mesh by 70 %.
    if (outer.require_improvement && !outer.size_limits && qk2 < opt.abandon_ratio * q_target) return qk2;
    std::vector<TetId> lagging;
    do {
        qk = qk2;
        lagging.clear();
        for (TetId t : K)
            if (tet_quality(m, t, ctx.quality) <= opt.smoothing_margin * q_target) lagging.push_back(t);
        if (lagging.empty()) break;
        SmoothingPassResult r = smoothing_pass(m, lagging, opt.smoothing, ctx);
        K.insert(K.end(), r.tets.begin(), r.tets.end());
        keep_alive(m, K);
        qk2 = worst_quality(m, K, ctx.quality);
    } while (--attempts > 0 && qk2 > qk && static_cast<int>(K.size()) < opt.max_improve_tets);
    return qk2;
}

}  // namespace

namespace {

// The number of tets each cavity vertex has once the cavity is replaced:
// its star now, less the cavity's tets at it, plus the new tets at it.
std::vector<long> star_sizes_after(const TetMesh& m, const std::vector<VertexId>& vertices,
                                   const std::vector<TetId>& cavity, const std::vector<TetVertices>& fresh) {
    std::vector<long> sizes(vertices.size());
    std::vector<TetId> star;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        const VertexId x = vertices[i];
        m.vertex_star(x, star);
        long n = static_cast<long>(star.size());
        for (TetId t : cavity) n -= m.local_index(t, x) >= 0;
        for (const TetVertices& t : fresh) n += std::find(t.begin(), t.end(), x) != t.end();
        sizes[i] = n;
    }
    return sizes;
}

// A cavity that touches itself at a vertex passes replace_tets' face checks
// (every face is covered twice or lies on the boundary) yet leaves that
// vertex's tets in two fans joined only at the vertex: a non-manifold mesh
// (a twisted bar's boundary insertion made one, which the simulation then
// refused to read). Each vertex's star, walked through faces, must reach
// every tet that uses it.
bool stars_are_single_fans(const TetMesh& m, const std::vector<VertexId>& vertices, const std::vector<long>& sizes,
                           VertexId inserted, const std::vector<TetId>& created) {
    std::vector<TetId> star;
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        if (sizes[i] == 0) continue;  // swallowed by the cavity: leaves the mesh
        m.vertex_star(vertices[i], star);
        if (static_cast<long>(star.size()) != sizes[i]) return false;
    }
    m.vertex_star(inserted, star);
    return star.size() == created.size();
}

// AttemptInsert; if (forbid_a, forbid_b) is given, the insertion also fails
// when that edge exists afterwards (Listing 6.2: the long edge must go).
OpOutcome insert_impl(TetMesh& m, const Vec3& p, const Vec3& home, const std::vector<TetId>& roots,
                      const std::vector<FaceRef>& split, const InsertionOptions& opt, const OpContext& ctx,
                      VertexId forbid_a, VertexId forbid_b) {
    const auto t0 = std::chrono::steady_clock::now();
    OpOutcome out;
    auto record = [&]() {
        if (!ctx.stats) return;
        auto& c = (*ctx.stats)[OpKind::insertion];
        ++c.attempts;
        c.successes += out.changed;
        c.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    Cavity cav;
    if (!find_optimal_cavity(m, p, roots, split, ctx.quality, opt.cavity, cav)) return record(), out;
    // Exact validity of every coned tet before touching the mesh.
    for (const auto& t : cav.new_tets) {
        Vec3 x[4];
        for (int i = 0; i < 4; ++i) x[i] = t[i] == kNone ? p : m.point(t[i]);
        if (orient3d(x[0], x[1], x[2], x[3]) <= 0) return record(), out;
    }
    const double q_i = worst_quality(m, cav.tets, ctx.quality);
    const bool on_boundary = !split.empty();
    SizeBounds bounds;  // size limits: N = the edges of the cavity
    if (ctx.size_limits) {
        bounds = neighbourhood_bounds(m, *ctx.size_limits, cav.tets);
        // The coned edges (p, x) are created first: checked before anything
        // else, so that cavity improvement starts from a state within the
        // rule (its own operations are then judged against valid edges).
        for (const auto& t : cav.new_tets)
            for (VertexId x : t)
                if (x != kNone && !bounds.within(ctx.size_limits->ratio(p, m.point(x)))) {
                    ctx.size_limits->count_rejection();
                    return record(), out;
                }
    }

    const double spire_ref = spire_reference(m, cav.tets, ctx);
    const SurfaceSnapshot surface = surface_snapshot(m, cav.tets, ctx);
    Checkpoint cp = m.checkpoint();
    VertexData data;
    data.home = home;
    const VertexId v = m.add_vertex(p, data);
    std::vector<TetVertices> fresh = cav.new_tets;
    for (auto& t : fresh)
        for (auto& x : t)
            if (x == kNone) x = v;
    std::vector<TetId> K;
    std::vector<VertexId> cavity_vertices;  // (the cavity's slots are reused by the new tets)
    for (TetId t : cav.tets)
        for (VertexId x : m.tet(t)) cavity_vertices.push_back(x);
    std::sort(cavity_vertices.begin(), cavity_vertices.end());
    cavity_vertices.erase(std::unique(cavity_vertices.begin(), cavity_vertices.end()), cavity_vertices.end());
    const std::vector<long> star_sizes = star_sizes_after(m, cavity_vertices, cav.tets, fresh);
    if (!try_replace_tets(m, cav.tets, fresh, K, ctx) || !stars_are_single_fans(m, cavity_vertices, star_sizes, v, K)) {
        m.rollback(cp);
        return record(), out;
    }
    // Vertices strictly inside the cavity (none with keep_vertices) lost
    // every tet: they leave the mesh, or they would stay in its output as
    // points of no tet (a simulator gives them no mass).
    for (VertexId x : cavity_vertices)
        if (m.vertex_alive(x) && m.vertex_tet(x) == kNone) m.remove_vertex(x);
    // The insertion's own change of the surface (a split face is the same
    // surface up to rounding); cavity improvement checks its operations itself.
    if (on_boundary && !surface_bound_holds(m, K, surface, ctx)) {
        m.rollback(cp);
        return record(), out;
    }
    if (on_boundary) setup_boundary_vertex(m, v, home, opt.classification);
    const double q_k = improve_cavity(m, v, K, q_i, opt, ctx);
    bool ok = !ctx.require_improvement || q_k > q_i;
    if (ok && forbid_a != kNone && m.find_edge_tet(forbid_a, forbid_b) != kNone) ok = false;
    // Size limits: every edge at the new vertex is created (§6.2); the flips
    // and smoothing of cavity improvement were checked one by one.
    if (ok && ctx.size_limits && !vertex_edges_within(m, *ctx.size_limits, v, bounds)) {
        ctx.size_limits->count_rejection();
        ok = false;
    }
    ok = ok && spire_guard_holds(m, K, spire_ref, ctx) && (!ctx.accept || ctx.accept(m, K));
    if (!ok) {
        m.rollback(cp);
        return record(), out;
    }
    m.commit(cp);
    out.changed = true;
    out.removed = std::move(cav.tets);
    out.created = std::move(K);
    return record(), out;
}

}  // namespace

OpOutcome attempt_insert(TetMesh& m, const Vec3& p, const Vec3& home, const std::vector<TetId>& roots,
                         const std::vector<FaceRef>& split, const InsertionOptions& opt, const OpContext& ctx) {
    return insert_impl(m, p, home, roots, split, opt, ctx, kNone, kNone);
}

OpOutcome split_edge(TetMesh& m, VertexId a, VertexId b, const InsertionOptions& opt, const OpContext& ctx) {
    const TetId t = m.find_edge_tet(a, b);
    if (t == kNone) return {};
    EdgeRing ring;
    detail::ring_from_tet(m, t, a, b, ring);
    const Vec3 p = 0.5 * (m.point(a) + m.point(b));
    if (!ring.boundary) return insert_impl(m, p, p, ring.tets, {}, opt, ctx, a, b);
    if (!opt.boundary_insertion) return {};
    // The two boundary faces of the edge: in the first and last ring tets,
    // opposite the ring's second and second-to-last vertices.
    const TetId t_first = ring.tets.front(), t_last = ring.tets.back();
    const std::vector<FaceRef> split = {{t_first, m.local_index(t_first, ring.ring[1])},
                                        {t_last, m.local_index(t_last, ring.ring[ring.ring.size() - 2])}};
    const Vec3 home = 0.5 * (m.vertex_data(a).home + m.vertex_data(b).home);
    return insert_impl(m, p, home, ring.tets, split, opt, ctx, a, b);
}

namespace {

// Boundary-edge midpoints that failed in this pass, with the number of
// successes the pass had made when they did. The tets of an edge's ring all
// try its midpoint; a failed attempt rolls the mesh back bit-identically
// (TetMesh::rollback), so as long as no attempt has succeeded since, the
// mesh is the one the failure saw and the retry would fail the same way.
// Sequential passes only: in speculative rounds attempts see other states.
class FailedEdges {
public:
    static std::uint64_t key(VertexId a, VertexId b) {
        return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
    }
    bool known(VertexId a, VertexId b) const {
        auto it = m_failed.find(key(a, b));
        return it != m_failed.end() && it->second == m_successes;
    }
    void failed(VertexId a, VertexId b) { m_failed[key(a, b)] = m_successes; }
    void succeeded() { ++m_successes; }

private:
    std::unordered_map<std::uint64_t, long> m_failed;
    long m_successes = 0;
};

// Listing 4.4's attempts at one tet t: its boundary-face barycenters, then its
// barycenter, then its boundary-edge midpoints, stopping at the first success.
OpOutcome insert_at_tet(TetMesh& m, TetId t, const InsertionOptions& opt, const OpContext& ctx, FailedEdges* memo) {
    if (t < 0 || t >= m.tet_capacity() || !m.tet_alive(t)) return {};
    auto home_of = [&](std::initializer_list<VertexId> vs) {
        Vec3 h = Vec3::Zero();
        for (VertexId x : vs) h += m.vertex_data(x).home;
        return Vec3(h / static_cast<double>(vs.size()));
    };
    const TetVertices tv = m.tet(t);
    // 1. Barycenters of boundary faces (§4.2.4).
    for (int f = 0; f < 4 && opt.boundary_insertion; ++f) {
        if (!m.is_boundary_face(t, f)) continue;
        auto fv = m.face_vertices(t, f);
        const Vec3 p = (m.point(fv[0]) + m.point(fv[1]) + m.point(fv[2])) / 3.0;
        OpOutcome o = attempt_insert(m, p, home_of({fv[0], fv[1], fv[2]}), {t}, {{t, f}}, opt, ctx);
        if (o.changed) return o;
    }
    // 2. The tet's barycenter.
    {
        const Vec3 p = (m.point(tv[0]) + m.point(tv[1]) + m.point(tv[2]) + m.point(tv[3])) / 4.0;
        OpOutcome o = attempt_insert(m, p, p, {t}, {}, opt, ctx);
        if (o.changed) return o;
    }
    // 3. Midpoints of boundary edges.
    for (int e = 0; e < 6 && opt.boundary_insertion; ++e) {
        const VertexId a = tv[kEdgeVertex[e][0]], b = tv[kEdgeVertex[e][1]];
        if (!m.tet_alive(t) || !m.is_boundary_vertex(a) || !m.is_boundary_vertex(b)) continue;
        if (memo && memo->known(a, b)) continue;
        EdgeRing ring;
        if (!m.edge_ring(a, b, ring) || !ring.boundary) continue;
        // The two boundary faces of the edge: in the first and last ring tets,
        // opposite the ring's end vertices.
        const TetId t_first = ring.tets.front(), t_last = ring.tets.back();
        const std::vector<FaceRef> split = {{t_first, m.local_index(t_first, ring.ring[1])},
                                            {t_last, m.local_index(t_last, ring.ring[ring.ring.size() - 2])}};
        OpOutcome o = attempt_insert(m, (m.point(a) + m.point(b)) / 2.0, home_of({a, b}), ring.tets, split, opt, ctx);
        if (o.changed) return o;
        if (memo) memo->failed(a, b);
    }
    return {};
}

}  // namespace

std::vector<TetId> insertion_pass(TetMesh& m, const std::vector<TetId>& K, const InsertionOptions& opt,
                                  const OpContext& ctx, SpeculativeRounds* spec) {
    std::vector<TetId> result(K.begin(), K.end());
    const bool sequential = !spec || static_cast<long>(K.size()) < kInsertionSpeculativeMin;
    FailedEdges memo;
    // An attempt's own region is the tet's vertices (the cavity grows beyond
    // them: a heuristic, see run_operations). Rounds of 64: an attempt costs
    // ~1 ms.
    auto op = [&](TetMesh& mesh, long i, const OpContext& c) {
        return insert_at_tet(mesh, K[static_cast<std::size_t>(i)], opt, c, sequential ? &memo : nullptr);
    };
    auto region = [&](const TetMesh& mesh, long i, std::vector<VertexId>& r) {
        const TetId t = K[static_cast<std::size_t>(i)];
        if (t >= 0 && t < mesh.tet_capacity() && mesh.tet_alive(t))
            for (VertexId v : mesh.tet(t)) r.push_back(v);
    };
    run_operations(m, static_cast<long>(K.size()), ctx, spec, op, region,
                   [&](const OpOutcome& o) {
                       memo.succeeded();
                       result.insert(result.end(), o.created.begin(), o.created.end());
                   },
                   kInsertionSpeculativeMin, 64);
    keep_alive(m, result);
    return result;
}

}  // namespace remesh

// SmoothingPass, reference §4.2.1 / Listing 4.1.
#include "passes/smoothing_pass.hpp"

#include "core/parallel_util.hpp"
#include "ops/surface_bound.hpp"
#include "passes/speculative_rounds.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>

namespace remesh {

namespace {
// Hash of v's star: tet ids, their vertices and the vertices' coordinate bits.
std::uint64_t star_signature(const TetMesh& mesh, VertexId v, std::vector<TetId>& star) {
    mesh.vertex_star(v, star);
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&h](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
    for (TetId t : star) {
        mix(static_cast<std::uint64_t>(t));
        for (VertexId w : mesh.tet(t)) {
            mix(static_cast<std::uint64_t>(w));
            const Vec3& p = mesh.point(w);
            for (int k = 0; k < 3; ++k) {
                std::uint64_t bits;
                std::memcpy(&bits, &p[k], sizeof bits);
                mix(bits);
            }
        }
    }
    return h;
}

}  // namespace

// Listing 4.1 lines 2-3 in speculative rounds (speculative_rounds.hpp). The
// test of a vertex is smooth_vertex on a mesh in the round-start state; its
// region is the vertices of its star (smooth_vertex reads their positions and
// writes v only). A clean successful test is committed by moving v to the
// tested position: nothing the optimization read has changed, so a re-run
// would compute the same point. The converged memo is read during the tests
// (no writes then) and written in the commit phase, with the signature of the
// state the decisive attempt saw.
void SmoothingPass::run_speculative(TetMesh& mesh, const OpContext& ctx, SpeculativeRounds& spec,
                                    SmoothingPassResult& res) {
    // Round size: a vertex costs 25-50 us, so 256 vertices amortize a round's
    // barrier and sync; smaller rounds see fewer neighbours of each other.
    constexpr long kRound = 256;
    m_order.clear();
    for (VertexId v : m_vertices)
        if (vertex_movable(mesh, v, m_options.boundary)) m_order.push_back(v);
    spec.begin(mesh, ctx);
    m_thread_ws.resize(static_cast<std::size_t>(spec.threads()));
    m_spec.resize(kRound);
    const OpContext& cctx = spec.commit_context();
    OpCounter& commit_counter = (*cctx.stats)[OpKind::smoothing];

    auto test = [&](TetMesh& m, const OpContext& c, int thread, long item, long slot, std::vector<VertexId>& region) {
        const VertexId v = m_order[static_cast<std::size_t>(item)];
        Speculation& r = m_spec[static_cast<std::size_t>(slot)];
        SmoothingWorkspace& ws = m_thread_ws[static_cast<std::size_t>(thread)];
        auto star_region = [&] {
            for (TetId t : ws.star)
                for (VertexId w : m.tet(t)) region.push_back(w);
        };
        r.skipped = false;
        if (m_remember) {
            r.sig = star_signature(m, v, ws.star);
            auto it = m_converged.find(v);
            if (it != m_converged.end() && it->second == r.sig) {
                r.skipped = true;
                star_region();  // an earlier commit nearby makes it worth a retest
                return false;
            }
        }
        if (m_remember) ws.star_of = v;  // star_signature just gathered it
        const bool ok = smooth_vertex(m, v, m_options, c, ws);
        star_region();
        if (ok) {
            r.x = m.point(v);
            r.gain = ws.objective_after - ws.objective_before;
            r.star = ws.star;
        }
        return ok;
    };
    auto commit = [&](long item, long slot, bool ok, bool stale, std::vector<VertexId>& changed) {
        const VertexId v = m_order[static_cast<std::size_t>(item)];
        const Speculation& r = m_spec[static_cast<std::size_t>(slot)];
        if (!ok) {
            if (r.skipped) return false;
            ++res.attempted;
            if (m_remember) m_converged[v] = r.sig;
            return false;
        }
        ++res.attempted;
        if (stale) {  // deferred kMaxDeferrals times: attempt for real on the current state
            std::uint64_t sig = 0;
            if (m_remember) {
                sig = star_signature(mesh, v, m_ws.star);
                auto it = m_converged.find(v);
                if (it != m_converged.end() && it->second == sig) return false;
                m_ws.star_of = v;
            }
            if (!smooth_vertex(mesh, v, m_options, cctx, m_ws)) {
                if (m_remember) m_converged[v] = sig;
                return false;
            }
            ++res.moved;
            res.objective_gain += m_ws.objective_after - m_ws.objective_before;
            m_touched.insert(m_touched.end(), m_ws.star.begin(), m_ws.star.end());
            if (m_remember) m_converged.erase(v);
            changed.push_back(v);
            return true;
        }
        // As smooth_vertex applies its result (smoothing.cpp).
        const double spire_ref = spire_reference(mesh, r.star, ctx);
        const SurfaceSnapshot surface = surface_snapshot(mesh, r.star, ctx);
        const Checkpoint cp = mesh.checkpoint();
        mesh.move_vertex(v, r.x);
        if (!spire_guard_holds(mesh, r.star, spire_ref, ctx) || !surface_bound_holds(mesh, r.star, surface, ctx) ||
            (ctx.accept && !ctx.accept(mesh, r.star))) {
            mesh.rollback(cp);
            if (m_remember) m_converged[v] = r.sig;
            return false;
        }
        mesh.commit(cp);
        ++commit_counter.successes;
        ++res.moved;
        res.objective_gain += r.gain;
        m_touched.insert(m_touched.end(), r.star.begin(), r.star.end());
        if (m_remember) m_converged.erase(v);
        changed.push_back(v);
        return true;
    };
    spec.run(mesh, static_cast<long>(m_order.size()), test, commit, kRound);
    spec.end(ctx);
}

SmoothingPassResult SmoothingPass::run(TetMesh& mesh, const std::vector<TetId>& K, const OpContext& ctx,
                                       SpeculativeRounds* spec) {
    const auto t_start = std::chrono::steady_clock::now();
    SmoothingPassResult res;

    // Line 1: V = the vertices of the (alive) tets of K, in ascending order.
    m_vertices.clear();
    for (TetId t : K) {
        if (t < 0 || t >= mesh.tet_capacity() || !mesh.tet_alive(t)) continue;
        for (VertexId v : mesh.tet(t)) m_vertices.push_back(v);
    }
    // Whole-mesh lists of ints: par::sort gives std::sort's result (equal
    // elements are identical) on all threads (docs/parallel.md, rules).
    const int nt = resolve_threads(ctx.threads);
    par::sort(m_vertices, std::less<>(), nt);
    m_vertices.erase(std::unique(m_vertices.begin(), m_vertices.end()), m_vertices.end());
    res.vertices = static_cast<long>(m_vertices.size());

    // Lines 2-3: smooth each vertex once.
    m_touched.clear();
    // 1024 vertices are ~30 ms of work: enough to amortize the per-pass copy.
    constexpr long kMinSpeculative = 1024;
    if (spec && static_cast<long>(m_vertices.size()) >= kMinSpeculative) {
        run_speculative(mesh, ctx, *spec, res);
    } else {
        for (std::size_t i = 0; i < m_vertices.size(); ++i) {
            const VertexId v = m_vertices[i];
            if (stop_requested(ctx, static_cast<long>(i))) break;
            if (!vertex_movable(mesh, v, m_options.boundary)) continue;
            std::uint64_t sig = 0;
            if (m_remember) {
                sig = star_signature(mesh, v, m_ws.star);
                auto it = m_converged.find(v);
                if (it != m_converged.end() && it->second == sig) continue;
                m_ws.star_of = v;
            }
            ++res.attempted;
            if (smooth_vertex(mesh, v, m_options, ctx, m_ws)) {
                ++res.moved;
                res.objective_gain += m_ws.objective_after - m_ws.objective_before;
                m_touched.insert(m_touched.end(), m_ws.star.begin(), m_ws.star.end());
                if (m_remember) m_converged.erase(v);
            } else if (m_remember) {
                m_converged[v] = sig;
            }
        }
    }

    // Line 4: K' = K ∪ tets that had a vertex moved.
    m_sorted_k.clear();
    res.tets.reserve(K.size() + m_touched.size());
    for (TetId t : K)
        if (t >= 0 && t < mesh.tet_capacity() && mesh.tet_alive(t)) m_sorted_k.push_back(t);
    par::sort(m_sorted_k, std::less<>(), nt);
    m_sorted_k.erase(std::unique(m_sorted_k.begin(), m_sorted_k.end()), m_sorted_k.end());
    if (m_sorted_k.size() == K.size()) {
        res.tets = K;  // common case: K already a set of alive tets
    } else {
        // Keep the first occurrence of each alive tet, in the given order.
        std::vector<char> seen(m_sorted_k.size(), 0);
        for (TetId t : K) {
            auto it = std::lower_bound(m_sorted_k.begin(), m_sorted_k.end(), t);
            if (it == m_sorted_k.end() || *it != t) continue;
            char& s = seen[it - m_sorted_k.begin()];
            if (!s) {
                s = 1;
                res.tets.push_back(t);
            }
        }
    }
    par::sort(m_touched, std::less<>(), nt);
    m_touched.erase(std::unique(m_touched.begin(), m_touched.end()), m_touched.end());
    for (TetId t : m_touched)
        if (!std::binary_search(m_sorted_k.begin(), m_sorted_k.end(), t)) res.tets.push_back(t);

    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return res;
}

SmoothingPassResult SmoothingPass::run_all(TetMesh& mesh, const OpContext& ctx, SpeculativeRounds* spec) {
    m_all.clear();
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t)) m_all.push_back(t);
    return run(mesh, m_all, ctx, spec);  // run() does not touch m_all
}

SmoothingPassResult smoothing_pass(TetMesh& mesh, const std::vector<TetId>& K, const SmoothingOptions& options,
                                   const OpContext& ctx) {
    SmoothingPass pass(options);
    return pass.run(mesh, K, ctx);
}

}  // namespace remesh

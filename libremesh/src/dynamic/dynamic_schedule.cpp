#include "dynamic/dynamic_schedule.hpp"

#include "passes/contraction_pass.hpp"
#include "passes/smoothing_pass.hpp"
#include "passes/speculative_rounds.hpp"

#include <remesh/mesh_quality.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace remesh {

namespace {

std::vector<TetId> alive_unique(const TetMesh& mesh, std::vector<TetId> a) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    a.erase(std::remove_if(a.begin(), a.end(), [&](TetId t) { return !mesh.tet_alive(t); }), a.end());
    return a;
}

std::vector<TetId> merged(const TetMesh& mesh, std::vector<TetId> a, const std::vector<TetId>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return alive_unique(mesh, std::move(a));
}

/// Thresholded means of Table 4.1 over a set of tets (§8.2.1 judges a pass on
/// the tets it returns, not on the whole mesh).
std::vector<double> set_means(const TetMesh& mesh, const std::vector<TetId>& tets, const QualityOptions& q) {
    const auto thresholds = thresholded_mean_thresholds(q.measure);
    std::vector<double> sums(thresholds.size(), 0.0);
    long n = 0;
    for (TetId t : tets) {
        if (!mesh.tet_alive(t)) continue;
        const double x = tet_quality(mesh, t, q);
        for (size_t i = 0; i < thresholds.size(); ++i) sums[i] += std::min(x, thresholds[i]);
        ++n;
    }
    for (double& s : sums) s = n ? s / static_cast<double>(n) : 0.0;
    return sums;
}

class ImproveTet {
public:
    /// `work_left`: what the step's work budget leaves this call (< 0: no budget).
    ImproveTet(TetMesh& mesh, const DynamicScheduleOptions& opt, const OpContext& ctx, long work_left)
        : m_mesh(mesh), m_opt(opt), m_ctx(ctx), m_smoother(opt.passes.smooth), m_work_left(work_left) {}

    bool operator()(TetId t) {
        m_A = {t};
        std::vector<TetId>& A = m_A;
        for (int round = 0; round < m_opt.max_rounds; ++round) {
            m_work += static_cast<long>(A.size());
            if (over_cap()) {
                m_capped = true;
                break;
            }
            if (m_opt.passes.topological() && topological_until_stalled(A)) return true;
            // Contraction, insertion and smoothing aim at the bad tets of A;
            // the good ones stay in A (§8.2.2) and keep their neighbourhood
            // available to the topological pass, but attacking them would only
            // remesh more volume.
            if (m_opt.passes.operations.contraction) {
                A = merged(m_mesh, A, edge_contraction_pass(m_mesh, bad(A), m_opt.passes.contract, m_ctx));
                if (good(A)) return true;
            }
            if (m_opt.passes.operations.insertion) {
                A = merged(m_mesh, A, insertion_pass(m_mesh, bad(A), m_opt.passes.insert, m_ctx));
                if (good(A)) return true;
            }
            if (m_opt.passes.operations.smoothing) {
                // From the second round on, the neighbours too: a bad tet
                // whose own vertices cannot move (fixed, or pinned by their
                // other tets) needs them smoothed first. Only the tets of A
                // near a bad one — A grows every round, and smoothing
                // all of it spread a repair that could not succeed over
                // nearly the whole of a thin mesh (octopus: 97 % of the
                // volume reshaped in one step).
                A = merged(m_mesh, A, m_smoother.run(m_mesh, round > 0 ? near_bad(A) : bad(A), m_ctx).tets);
                if (good(A)) return true;
            }
            if (bad(A).empty()) return true;
        }
        return good(A);
    }

    bool capped() const { return m_capped; }
    /// The sizes of A summed over the passes run: the work of this call.
    long work() const { return m_work; }
    /// A's bad tets once operator() returned (what a failed repair left).
    std::vector<TetId> left_bad() const { return bad(m_A); }

private:
    bool over_cap() const {
        return (m_opt.max_tets > 0 && m_mesh.num_tets() > m_opt.max_tets) || (m_work_left >= 0 && m_work > m_work_left);
    }
    std::vector<TetId> bad(const std::vector<TetId>& A) const { return m_opt.bound.bad_tets(m_mesh, A); }
    bool good(const std::vector<TetId>& A) const { return m_opt.bound.all_good(m_mesh, A); }
    /// The tets of A within two vertex rings of A's bad tets: those sharing
    /// a vertex with a bad tet, and those sharing a vertex with one of these.
    /// If A holds nothing but its bad tets (every pass failed, so A did not
    /// grow), the rings are taken from the mesh: a bad tet whose only free
    /// vertex is pinned by its other tets (three corners in a clamp) needs
    /// that vertex's neighbours moved. Otherwise from A only: taking them
    /// from the mesh every round grows A faster, and a large-motion twist
    /// of cube1k then ran into the step's work cap.
    std::vector<TetId> near_bad(const std::vector<TetId>& A) const {
        const std::vector<TetId> bad_tets = bad(A);
        const bool stuck = alive_unique(m_mesh, A).size() <= bad_tets.size();
        std::vector<TetId> near = bad_tets, star;
        for (int ring = 0; ring < 2; ++ring) {
            std::vector<VertexId> corners;
            for (TetId t : near)
                for (VertexId v : m_mesh.tet(t)) corners.push_back(v);
            std::sort(corners.begin(), corners.end());
            corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
            near.clear();
            if (stuck) {
                for (VertexId v : corners) {
                    m_mesh.vertex_star(v, star);
                    near.insert(near.end(), star.begin(), star.end());
                }
                near = alive_unique(m_mesh, std::move(near));
                continue;
            }
            for (TetId t : A) {
                if (!m_mesh.tet_alive(t)) continue;
                const TetVertices& v = m_mesh.tet(t);
                if (std::any_of(v.begin(), v.end(),
                                [&](VertexId x) { return std::binary_search(corners.begin(), corners.end(), x); }))
                    near.push_back(t);
            }
        }
        return near;
    }

    // Lines 5-10 of Listing 8.1: TopologicalPass repeated while A improves
    // sufficiently (§8.2.1); a pass that lowers A's worst quality is undone.
    bool topological_until_stalled(std::vector<TetId>& A) {
        for (;;) {
            const double w0 = worst_quality(m_mesh, A, m_ctx.quality);
            const std::vector<double> means0 = set_means(m_mesh, A, m_ctx.quality);
            m_work += static_cast<long>(A.size());
            const Checkpoint cp = m_mesh.checkpoint();
            std::vector<TetId> K = alive_unique(m_mesh, topological_pass(m_mesh, A, m_ctx, m_opt.passes.topo));
            const double w1 = worst_quality(m_mesh, K, m_ctx.quality);
            if (w1 < w0) {
                m_mesh.rollback(cp);
                return false;
            }
            m_mesh.commit(cp);
            const std::vector<double> means1 = set_means(m_mesh, K, m_ctx.quality);
            bool progress = w1 > w0;
            for (size_t i = 0; i < means0.size() && !progress; ++i)
                progress = means1[i] >= means0[i] + m_opt.topological_mean_gain;
            A = std::move(K);
            if (good(A)) return true;
            if (!progress || over_cap()) return false;
        }
    }

    TetMesh& m_mesh;
    const DynamicScheduleOptions& m_opt;
    const OpContext& m_ctx;
    SmoothingPass m_smoother;
    std::vector<TetId> m_A;  // the growing set of Listing 8.1
    long m_work_left;
    long m_work = 0;
    bool m_capped = false;
};

}  // namespace

DynamicScheduleResult dynamic_improve_mesh(TetMesh& mesh, const DynamicScheduleOptions& opt, const OpContext& ctx,
                                           SpeculativeRounds* spec, const std::vector<TetId>* candidates) {
    DynamicScheduleResult r;
    std::vector<TetId> all;
    if (!candidates) {
        all.reserve(mesh.num_tets());
        for (TetId t = 0; t < mesh.tet_capacity(); ++t)
            if (mesh.tet_alive(t)) all.push_back(t);
    }
    const std::vector<TetId> B = opt.bound.bad_tets(mesh, candidates ? *candidates : all);
    r.bad_before = static_cast<long>(B.size());
    // Per bad tet, what its last ImproveTet did: written by the attempt itself
    // (test or commit), and the last attempt of an item is the one whose
    // outcome the mesh keeps — the same for any thread count.
    enum class Fate : char { skipped, repaired, failed, abandoned, capped, covered };
    std::vector<Fate> fate(B.size(), Fate::skipped);
    std::vector<std::string> abandon_reason(B.size());
    // Bounded work: a failed ImproveTet worked on every tet of its set A
    // for all its rounds, so the bad tets of B it left in A are not attempted
    // again in this sweep. Without this, each bad tet of one cluster (a
    // region of inverted or collapsed tets) reruns the whole cluster's
    // repair: 189 bad tets of a roughly shaken cube1k, each failing with
    // |A| ≈ 570 after 10 rounds, took 2 minutes for one step. A later sweep
    // (the caller's) tries them again. Items name B's tets by index; a tet of
    // A is B[j] if it sits at B[j]'s handle with B[j]'s corners (handles of
    // pre-existing tets are the same on every thread's copy). covers[i]
    // is written by item i's attempt, covered[] only at its commit, in item
    // order: the same for any thread count.
    std::vector<std::int32_t> index_in_B(static_cast<std::size_t>(mesh.tet_capacity()), -1);
    std::vector<TetVertices> corners_in_B(B.size());
    for (std::size_t k = 0; k < B.size(); ++k) {
        index_in_B[static_cast<std::size_t>(B[k])] = static_cast<std::int32_t>(k);
        corners_in_B[k] = mesh.tet(B[k]);
    }
    std::vector<std::vector<std::int32_t>> covers(B.size());
    // The step's work budget, spent in commit order (work_of[i] is written
    // by item i's attempt): every attempt sees the sum of the commits before
    // its round, whatever the thread count.
    std::vector<long> work_of(B.size(), 0);
    long work = 0;
    auto work_left = [&] { return opt.work_budget < 0 ? -1L : std::max(0L, opt.work_budget - work); };
    std::vector<char> covered(B.size(), 0);
    auto left_in_B = [&](const TetMesh& m, const std::vector<TetId>& left, std::vector<std::int32_t>& out) {
        out.clear();
        for (TetId x : left)
            if (x >= 0 && static_cast<std::size_t>(x) < index_in_B.size()) {
                const std::int32_t j = index_in_B[static_cast<std::size_t>(x)];
                if (j >= 0 && m.tet(x) == corners_in_B[static_cast<std::size_t>(j)]) out.push_back(j);
            }
    };
    const bool rounds = spec && static_cast<long>(B.size()) >= kInsertionSpeculativeMin;
    // One ImproveTet call as an operation: its own transaction; an operation
    // that meets a configuration it cannot retriangulate (replace_tets
    // refuses, the mesh untouched) abandons this tet's repair, not the whole
    // step. A repair that does not bring A within bounds keeps what it
    // improved (the mesh changed), like the sequential Listing 8.1.
    auto op = [&](TetMesh& m, long i, const OpContext& c) {
        const auto k = static_cast<std::size_t>(i);
        fate[k] = Fate::skipped;
        covers[k].clear();
        work_of[k] = 0;
        const TetId t = B[k];
        if (!m.tet_alive(t) || !opt.bound.bad(m, t)) return OpOutcome{};
        if (covered[k]) {
            fate[k] = Fate::covered;
            return OpOutcome{};
        }
        // Bounded work: a repair that keeps growing the mesh (insertions
        // around inverted or collapsing input) stops here, and the step
        // reports the tets it left out of bounds.
        if ((opt.max_tets > 0 && m.num_tets() > opt.max_tets) || work_left() == 0) {
            fate[k] = Fate::capped;
            return OpOutcome{};
        }
        const Checkpoint cp = m.checkpoint();
        bool ok = false;
        try {
            ImproveTet improve(m, opt, c, work_left());
            ok = improve(t);
            work_of[k] = improve.work();
            if (improve.capped()) fate[k] = Fate::capped;
            if (!ok) left_in_B(m, improve.left_bad(), covers[k]);
        } catch (const std::logic_error& e) {
            m.rollback_nested(cp);
            fate[k] = Fate::abandoned;
            abandon_reason[k] = e.what();
            return OpOutcome{};
        }
        if (fate[k] != Fate::capped) fate[k] = ok ? Fate::repaired : Fate::failed;
        OpOutcome out;
        if (!rounds) {  // sequential: nothing reads the outcome
            m.commit(cp);
            out.changed = true;
            return out;
        }
        const JournalChanges changes = m.changes_since(cp);
        m.commit(cp);
        // removed: the tets of the state before; created: the tets now alive
        // that changed, and the stars of moved vertices (their shape changed),
        // so that the rounds mark every vertex the repair touched.
        for (const auto& e : changes.tets) {
            if (e.alive) out.removed.push_back(e.tet);
            if (m.tet_alive(e.tet)) out.created.push_back(e.tet);
        }
        std::vector<TetId> star;
        for (const auto& v : changes.vertices)
            if (v.alive && m.vertex_alive(v.vertex) && m.point(v.vertex) != v.position) {
                m.vertex_star(v.vertex, star);
                out.created.insert(out.created.end(), star.begin(), star.end());
            }
        out.created = alive_unique(m, std::move(out.created));
        out.changed = !changes.tets.empty() || !changes.vertices.empty();
        return out;
    };
    auto region = [&](const TetMesh& m, long i, std::vector<VertexId>& reg) {
        const TetId t = B[static_cast<std::size_t>(i)];
        if (t >= 0 && t < m.tet_capacity() && m.tet_alive(t))
            for (VertexId v : m.tet(t)) reg.push_back(v);
    };
    // ImproveTet costs about what an insertion attempt does: the same round
    // size and threshold as the insertion pass (a heuristic region, as there:
    // A grows beyond the tet).
    auto on_commit = [&](long i, const OpOutcome&) {
        for (std::int32_t j : covers[static_cast<std::size_t>(i)]) covered[static_cast<std::size_t>(j)] = 1;
        work += work_of[static_cast<std::size_t>(i)];
    };
    run_operations(mesh, static_cast<long>(B.size()), ctx, spec, op, region, on_commit, kInsertionSpeculativeMin, 64);
    r.work = work;
    for (std::size_t k = 0; k < B.size(); ++k) {
        switch (fate[k]) {
            case Fate::skipped: break;
            case Fate::repaired: ++r.attempted, ++r.repaired; break;
            case Fate::failed: ++r.attempted, ++r.failed; break;
            case Fate::capped: ++r.capped; break;
            case Fate::covered: ++r.failed, ++r.covered; break;
            case Fate::abandoned:
                ++r.attempted, ++r.failed, ++r.abandoned;
                if (ctx.logger) ctx.logger->warning("dynamic repair of one tet abandoned: " + abandon_reason[k]);
                break;
        }
    }
    return r;
}

}  // namespace remesh

#include "dynamic/dynamic_schedule.hpp"

#include <remesh/mesh_quality.hpp>

#include <algorithm>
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
    ImproveTet(TetMesh& mesh, const DynamicScheduleOptions& opt, const OpContext& ctx)
        : m_mesh(mesh), m_opt(opt), m_ctx(ctx), m_smoother(opt.smooth) {}

    bool operator()(TetId t) {
        std::vector<TetId> A{t};
        for (int round = 0; round < m_opt.max_rounds; ++round) {
            if (m_opt.topological && topological_until_stalled(A)) return true;
            // Contraction, insertion and smoothing aim at the bad tets of A;
            // the good ones stay in A (§8.2.2) and keep their neighbourhood
            // available to the topological pass, but attacking them would only
            // remesh more volume.
            if (m_opt.contraction) {
                A = merged(m_mesh, A, edge_contraction_pass(m_mesh, bad(A), m_opt.contract, m_ctx));
                if (good(A)) return true;
            }
            if (m_opt.insertion) {
                A = merged(m_mesh, A, insertion_pass(m_mesh, bad(A), m_opt.insert, m_ctx));
                if (good(A)) return true;
            }
            if (m_opt.smoothing) {
                A = merged(m_mesh, A, m_smoother.run(m_mesh, bad(A), m_ctx).tets);
                if (good(A)) return true;
            }
            if (bad(A).empty()) return true;
        }
        return good(A);
    }

private:
    std::vector<TetId> bad(const std::vector<TetId>& A) const { return m_opt.bound.bad_tets(m_mesh, A); }
    bool good(const std::vector<TetId>& A) const { return m_opt.bound.all_good(m_mesh, A); }

    // Lines 5-10 of Listing 8.1: TopologicalPass repeated while A improves
    // sufficiently (§8.2.1); a pass that lowers A's worst quality is undone.
    bool topological_until_stalled(std::vector<TetId>& A) {
        for (;;) {
            const double w0 = worst_quality(m_mesh, A, m_ctx.quality);
            const std::vector<double> means0 = set_means(m_mesh, A, m_ctx.quality);
            const Checkpoint cp = m_mesh.checkpoint();
            std::vector<TetId> K = alive_unique(m_mesh, topological_pass(m_mesh, A, m_ctx, m_opt.topo));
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
            if (!progress) return false;
        }
    }

    TetMesh& m_mesh;
    const DynamicScheduleOptions& m_opt;
    const OpContext& m_ctx;
    SmoothingPass m_smoother;
};

}  // namespace

DynamicScheduleResult dynamic_improve_mesh(TetMesh& mesh, const DynamicScheduleOptions& opt, const OpContext& ctx) {
    DynamicScheduleResult r;
    std::vector<TetId> all;
    all.reserve(mesh.num_tets());
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t)) all.push_back(t);
    const std::vector<TetId> B = opt.bound.bad_tets(mesh, all);
    r.bad_before = static_cast<long>(B.size());
    ImproveTet improve(mesh, opt, ctx);
    for (TetId t : B) {
        if (!mesh.tet_alive(t) || !opt.bound.bad(mesh, t)) continue;
        ++r.attempted;
        // Each ImproveTet is its own transaction: an operation that meets a
        // configuration it cannot retriangulate (replace_tets refuses, the
        // mesh untouched) abandons this tet's repair, not the whole step.
        const Checkpoint cp = mesh.checkpoint();
        bool ok = false;
        try {
            ok = improve(t);
        } catch (const std::logic_error& e) {
            mesh.rollback_nested(cp);
            ++r.failed;
            ++r.abandoned;
            if (ctx.logger) ctx.logger->warning(std::string("dynamic repair of one tet abandoned: ") + e.what());
            continue;
        }
        mesh.commit(cp);
        if (ok)
            ++r.repaired;
        else
            ++r.failed;
    }
    return r;
}

}  // namespace remesh

// Speculative rounds (speculative_rounds.hpp; docs/parallel.md).
#include "ops/speculative_rounds.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace remesh {

void speculative_parallel_tests(int threads, long count, const std::function<void(int, long)>& fn) {
#ifdef _OPENMP
    if (threads > 1) {
        // schedule(dynamic, 1): test costs vary by orders of magnitude (most
        // attempts fail early); which thread tests a slot never matters.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
        for (long s = 0; s < count; ++s) fn(omp_get_thread_num(), s);
        return;
    }
#endif
    (void)threads;
    for (long s = 0; s < count; ++s) fn(0, s);
}

void SpeculativeRounds::begin(TetMesh& mesh, const OpContext& ctx) {
    m_threads = std::max(1, resolve_threads(ctx.quality.threads));
    while (static_cast<int>(m_copies.size()) < m_threads - 1) m_copies.push_back(std::make_unique<TetMesh>());
    m_thread.resize(static_cast<std::size_t>(m_threads));
    for (ThreadState& t : m_thread) {
        t.stats = OpStatistics{};
        t.ctx = ctx;
        t.ctx.stats = &t.stats;
        t.ctx.logger = nullptr;  // only the calling thread logs
    }
    m_commit_stats = OpStatistics{};
    m_commit_ctx = ctx;
    m_commit_ctx.stats = &m_commit_stats;
    // Full copies: the mesh may have changed since the last pass (other
    // passes, the caller). Each copy is written by its own thread.
    const int copies = m_threads - 1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(copies) if (copies > 1)
#endif
    for (int k = 0; k < copies; ++k) m_copies[static_cast<std::size_t>(k)]->assign_state(mesh);
}

void SpeculativeRounds::end(const OpContext& ctx) {
    if (!ctx.stats) return;
    OpStatistics& out = *ctx.stats;
    for (int k = 0; k < static_cast<int>(OpKind::count); ++k) {
        OpCounter& o = out.ops[static_cast<std::size_t>(k)];
        const OpCounter& c = m_commit_stats.ops[static_cast<std::size_t>(k)];
        o.successes += c.successes;
        o.seconds += c.seconds;
        for (const ThreadState& t : m_thread) {  // fixed order
            o.attempts += t.stats.ops[static_cast<std::size_t>(k)].attempts;
            o.seconds += t.stats.ops[static_cast<std::size_t>(k)].seconds;
        }
    }
    for (const ThreadState& t : m_thread) out.ring_limit_hits += t.stats.ring_limit_hits;
}

bool SpeculativeRounds::dirty(const std::vector<VertexId>& region) const {
    for (VertexId v : region)
        if (v >= 0 && static_cast<std::size_t>(v) < m_dirty.size() && m_dirty[static_cast<std::size_t>(v)]) return true;
    return false;
}

void SpeculativeRounds::mark(const std::vector<VertexId>& vertices) {
    for (VertexId v : vertices) {
        if (v < 0) continue;
        if (static_cast<std::size_t>(v) >= m_dirty.size()) m_dirty.resize(static_cast<std::size_t>(v) + 1, 0);
        char& d = m_dirty[static_cast<std::size_t>(v)];
        if (!d) {
            d = 1;
            m_marked.push_back(v);
        }
    }
}

void SpeculativeRounds::clear_marks() {
    for (VertexId v : m_marked) m_dirty[static_cast<std::size_t>(v)] = 0;
    m_marked.clear();
}

void SpeculativeRounds::sync(TetMesh& mesh, const Checkpoint& cp) {
    const int copies = m_threads - 1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(copies) if (copies > 1)
#endif
    for (int k = 0; k < copies; ++k) m_copies[static_cast<std::size_t>(k)]->assign_changes(mesh, cp);
    mesh.commit(cp);
}

void append_created_vertices(const TetMesh& mesh, const OpOutcome& o, std::vector<VertexId>& out) {
    for (TetId t : o.created)
        if (t >= 0 && t < mesh.tet_capacity() && mesh.tet_alive(t))
            for (VertexId v : mesh.tet(t)) out.push_back(v);
}

bool SpeculativeRounds::copies_in_sync(const TetMesh& mesh) const {
    for (int k = 0; k < m_threads - 1; ++k)
        if (!m_copies[static_cast<std::size_t>(k)]->bit_identical(mesh)) return false;
    return true;
}

}  // namespace remesh

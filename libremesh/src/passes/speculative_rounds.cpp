// Speculative rounds (speculative_rounds.hpp; docs/parallel.md).
#include "passes/speculative_rounds.hpp"
#include "core/tet_mesh_internals.hpp"

#include "core/parallel_util.hpp"

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <mutex>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace remesh {

namespace {
// How long a helper spins for the next phase before it blocks (TeamSync::next).
constexpr int kHelperSpinMicroseconds = 300;
}  // namespace

void SpeculativeRounds::begin(TetMesh& mesh, const OpContext& ctx) {
    m_threads = std::max(1, resolve_threads(ctx.threads));
    while (static_cast<int>(m_copies.size()) < m_threads - 1) m_copies.push_back(std::make_unique<TetMesh>());
    m_thread.resize(static_cast<std::size_t>(m_threads));
    for (ThreadState& t : m_thread) {
        t.stats = OpStatistics{};
        t.ctx = ctx;
        t.ctx.stats = &t.stats;
        t.ctx.logger = nullptr;  // only the calling thread logs
    }
    m_timing = Timing{};
    m_commit_stats = OpStatistics{};
    m_commit_ctx = ctx;
    m_commit_ctx.stats = &m_commit_stats;
    // Full copies: the mesh may have changed since the last pass (other
    // passes, the caller). Each copy is written by its own thread.
    const int copies = m_threads - 1;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(copies) if (copies > 1)
#endif
    for (int k = 0; k < copies; ++k) TetMeshInternals::assign_state(*m_copies[static_cast<std::size_t>(k)], mesh);
}

void SpeculativeRounds::end(const OpContext& ctx) {
    if (ctx.logger) {
        char line[256];
        std::snprintf(line, sizeof line,
                      "speculative rounds: %ld candidates, %ld rounds, %ld deferrals, %d threads, "
                      "test %.3f s, commit+sync %.3f s, %ld tests by helper threads, %ld replayed, %ld re-run",
                      m_timing.candidates, m_timing.rounds, m_timing.deferrals, m_threads, m_timing.test_seconds,
                      m_timing.serial_seconds, m_timing.helper_tests, m_timing.replayed, m_timing.reruns);
        ctx.logger->debug(line);
    }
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

namespace {
std::uint64_t mix(std::uint64_t z) {  // splitmix64 finalizer
    z += 0x9e3779b97f4a7c15ull;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}
}  // namespace

void SpeculativeRounds::initial_queue(long n) {
    std::vector<std::pair<std::uint64_t, long>> keyed(static_cast<std::size_t>(n));
    for (long i = 0; i < n; ++i) keyed[static_cast<std::size_t>(i)] = {mix(static_cast<std::uint64_t>(i)), i};
    par::sort(keyed, std::less<>(), m_threads);  // (hash, index): a strict total order, so std::sort's result
    m_queue.clear();
    m_queue.reserve(static_cast<std::size_t>(n));
    for (const auto& k : keyed) m_queue.push_back({k.second, 0});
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

void SpeculativeRounds::test_slot(TetMesh& m, const TestFn& test, int thread, std::size_t pos, long s) {
    std::vector<VertexId>& region = m_region[static_cast<std::size_t>(s)];
    region.clear();
    const Checkpoint cp = m.checkpoint();
    try {
        m_ok[static_cast<std::size_t>(s)] =
            test(m, m_thread[static_cast<std::size_t>(thread)].ctx, thread, m_queue[pos + static_cast<std::size_t>(s)].index,
                 s, region);
        m.rollback(cp);
    } catch (...) {
        // Rethrown by the calling thread after the test phase (the smallest slot's).
        m_error[static_cast<std::size_t>(s)] = std::current_exception();
        m.rollback_nested(cp);
    }
}

// The commit phase of a round (calling thread, queue order). Returns false
// if a test threw (nothing committed; the caller rethrows).
bool SpeculativeRounds::commit_round(TetMesh& mesh, const CommitFn& commit, std::size_t pos, long count) {
    for (long s = 0; s < count; ++s)
        if (m_error[static_cast<std::size_t>(s)]) return false;
    for (long s = 0; s < count; ++s) {
        const Item item = m_queue[pos + static_cast<std::size_t>(s)];
        const std::vector<VertexId>& region = m_region[static_cast<std::size_t>(s)];
        const bool stale = dirty(region);
        if (stale && item.deferrals < kMaxDeferrals) {
            m_queue.push_back({item.index, item.deferrals + 1});
            ++m_timing.deferrals;
            continue;
        }
        m_touched.clear();
        if (commit(item.index, s, m_ok[static_cast<std::size_t>(s)] != 0, stale, m_touched)) {
            mark(region);
            mark(m_touched);
        }
    }
    clear_marks();
    return true;
}

namespace {

enum class Phase { test, finish };

// The hand-off between the calling thread (the lead: the loop and the commit
// phases) and the helper threads (tests). They wait on a condition
// variable, not in OpenMP barriers: libgomp's barriers spin (~300k
// iterations) before sleeping, and a thread spinning through every commit
// phase took the CPU share of the working thread on this shared machine
// (sched_autogroup): lshape_delaunay ran 4x slower at 2 threads than at 1.
// The lead's own waits (for the helpers' sync, then for their last tests)
// are short, so it spins for a few microseconds before blocking: one sleep
// and wake-up per round and helper (the helper's, across the commit phase)
// instead of four.
class TeamSync {
public:
    // Lead: starts phase p for the team's helpers; `sync`: they first bring
    // their copies up to date with the journal since the lead's checkpoint.
    void start(int team, Phase p, bool sync) {
        if (team <= 1) return;
        {
            std::lock_guard<std::mutex> lk(m_mu);
            m_phase = p;
            m_sync_first = sync;
            m_to_sync.store(sync ? team - 1 : 0, std::memory_order_relaxed);
            m_to_test.store(p == Phase::test ? team - 1 : 0, std::memory_order_relaxed);
            m_generation.fetch_add(1, std::memory_order_release);
        }
        m_work_cv.notify_all();
    }
    // Helper: the phase after `seen` (updated), and whether to sync first.
    Phase next(long& seen, bool& sync) {
        // The commit phase between two test phases is short now that commits
        // replay recorded changes (~0.2 ms per round on armadillo_large):
        // spin that long before blocking, so that the lead rarely waits for
        // this thread's wake-up.
        const auto spin_end = Clock::now() + std::chrono::microseconds(kHelperSpinMicroseconds);
        while (m_generation.load(std::memory_order_acquire) == seen && Clock::now() < spin_end) pause();
        std::unique_lock<std::mutex> lk(m_mu);
        m_work_cv.wait(lk, [&] { return m_generation.load(std::memory_order_relaxed) != seen; });
        seen = m_generation.load(std::memory_order_relaxed);
        sync = m_sync_first;
        return m_phase;
    }
    void synced() { arrive(m_to_sync); }
    void tested() { arrive(m_to_test); }
    void await_synced() { await(m_to_sync); }
    void await_tested() { await(m_to_test); }

private:
    using Clock = std::chrono::steady_clock;
    static void pause() {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
    // Helper side: the last one of a counter wakes the lead.
    void arrive(std::atomic<int>& counter) {
        if (counter.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard<std::mutex> lk(m_mu);
            m_done_cv.notify_one();
        }
    }
    // Lead side: spin briefly, then block.
    void await(std::atomic<int>& counter) {
        const auto spin_end = Clock::now() + std::chrono::microseconds(20);
        do {
            if (counter.load(std::memory_order_acquire) == 0) return;
            pause();
        } while (Clock::now() < spin_end);
        std::unique_lock<std::mutex> lk(m_mu);
        m_done_cv.wait(lk, [&] { return counter.load(std::memory_order_acquire) == 0; });
    }

    std::mutex m_mu;
    std::condition_variable m_work_cv, m_done_cv;
    Phase m_phase = Phase::test;
    bool m_sync_first = false;
    std::atomic<long> m_generation{0};
    std::atomic<int> m_to_sync{0}, m_to_test{0};  // helpers still syncing / testing
};

}  // namespace

// What one pass's lead and helpers share.
struct SpeculativeRounds::PassRun {
    TetMesh& mesh;
    const TestFn& test;
    const CommitFn& commit;
    long round;                      // candidates per round
    TeamSync sync;
    std::atomic<long> next_slot{0};  // the round's next untested slot
    std::atomic<long> helper_tests{0};
    long count = 0;                  // candidates in the current round
    std::size_t pos = 0;             // the current round's first queue position
    Checkpoint cp;                   // the commit phase's journal, read by the helpers' sync
    std::exception_ptr error;

    PassRun(TetMesh& m, const TestFn& t, const CommitFn& c, long r) : mesh(m), test(t), commit(c), round(r) {}
};

// Tests slots of the current round until none is left.
void SpeculativeRounds::test_round(PassRun& run, int thread) {
    TetMesh& m = test_mesh(run.mesh, thread);
    long tested = 0;
    for (long s; (s = run.next_slot.fetch_add(1, std::memory_order_relaxed)) < run.count; ++tested)
        test_slot(m, run.test, thread, run.pos, s);
    if (thread > 0) run.helper_tests.fetch_add(tested, std::memory_order_relaxed);
}

// A helper thread: sync its copy when asked, test, until the pass finishes.
void SpeculativeRounds::help(PassRun& run, int thread) {
    long seen = 0;
    for (;;) {
        bool sync = false;
        const Phase p = run.sync.next(seen, sync);
        if (sync) {
            TetMeshInternals::assign_changes(*m_copies[static_cast<std::size_t>(thread - 1)], run.mesh, run.cp);
            run.sync.synced();
        }
        if (p == Phase::finish) return;
        test_round(run, thread);
        run.sync.tested();
    }
}

// Ends the commit phase's checkpoint once the helpers have read it.
void SpeculativeRounds::close_commits(PassRun& run) {
    if (run.cp.depth == 0) return;
    run.sync.await_synced();  // the copies read the journal since cp
    run.mesh.commit(run.cp);
    run.cp = Checkpoint{};
}

// The calling thread: each round's tests (with the helpers), then its
// commits in queue order; an exception stops the pass at the round start.
void SpeculativeRounds::lead(PassRun& run, int team) {
    using Clock = std::chrono::steady_clock;
    try {
        for (run.pos = 0; run.pos < m_queue.size(); run.pos += static_cast<std::size_t>(run.round)) {
            // (The helpers are between rounds here: stopping is a normal end.)
            if (m_commit_ctx.stop && m_commit_ctx.stop()) break;
            const auto t0 = Clock::now();
            ++m_timing.rounds;
            run.count = std::min<long>(run.round, static_cast<long>(m_queue.size() - run.pos));
            m_error.assign(static_cast<std::size_t>(run.count), nullptr);
            run.next_slot.store(0, std::memory_order_relaxed);
            run.sync.start(team, Phase::test, run.cp.depth > 0);
            close_commits(run);
            const auto t1 = Clock::now();
            test_round(run, 0);
            if (team > 1) run.sync.await_tested();
            const auto t2 = Clock::now();
            m_timing.test_seconds += std::chrono::duration<double>(t2 - t1).count();
            // Commit phase, journalled for the sync of the copies.
            if (team > 1) run.cp = run.mesh.checkpoint();
            if (!commit_round(run.mesh, run.commit, run.pos, run.count)) {
                for (const std::exception_ptr& e : m_error)
                    if (e) std::rethrow_exception(e);
            }
            m_timing.serial_seconds += std::chrono::duration<double>(Clock::now() - t2).count() +
                                       std::chrono::duration<double>(t1 - t0).count();
        }
        const auto t3 = Clock::now();
        run.sync.start(team, Phase::finish, run.cp.depth > 0);  // the last sync
        close_commits(run);
        m_timing.serial_seconds += std::chrono::duration<double>(Clock::now() - t3).count();
    } catch (...) {
        run.error = std::current_exception();
        // Helpers still testing or syncing must finish first (they read the mesh).
        if (team > 1) {
            run.sync.await_tested();
            run.sync.await_synced();
        }
        if (run.cp.depth > 0) run.mesh.rollback_nested(run.cp);
        run.cp = Checkpoint{};
        run.sync.start(team, Phase::finish, false);
    }
}

// The rounds. With several threads, one OpenMP region spans the whole pass:
// thread 0 (the calling thread) leads, the others help (TeamSync).
void SpeculativeRounds::run_impl(TetMesh& mesh, long n, long round, const TestFn& test, const CommitFn& commit) {
    m_timing.candidates += n;
    // Rounds of at most 1/64 of the candidates: on small meshes a round of
    // `round` candidates would cover so much of the mesh that most of them
    // saw an earlier commit nearby and were deferred.
    round = std::max<long>(std::min<long>(round, n / 64), std::min<long>(round, kMinRound));
    initial_queue(n);
    m_ok.resize(static_cast<std::size_t>(round));
    m_region.resize(static_cast<std::size_t>(round));
    PassRun run(mesh, test, commit, round);
    if (m_threads <= 1) {
        lead(run, 1);
    } else {
#ifdef _OPENMP
#pragma omp parallel num_threads(m_threads)
        {
            // The runtime may give fewer threads (e.g. a nested region): the
            // team tests on the meshes it has; the result is the same.
            const int team = omp_get_num_threads();
            if (omp_get_thread_num() == 0) lead(run, team);
            else help(run, omp_get_thread_num());
        }
#else
        lead(run, 1);
#endif
    }
    m_timing.helper_tests += run.helper_tests.load();
    if (run.error) std::rethrow_exception(run.error);
}

bool apply_speculative_test(TetMesh& mesh, SpeculativeRounds& spec, SpeculativeTest& t, bool stale, OpOutcome& out) {
    const bool replay =
        !stale && t.patch.replayable() && !spec.dirty(t.patch.vertices()) && t.patch.matches(mesh);
    spec.count_commit(replay);
    if (!replay) return false;
    t.patch.apply(mesh);
    out.changed = true;
    out.removed.clear();
    out.created.clear();
    // Removed: the tets of the round-start state (same handles on the mesh);
    // a tet the attempt created and removed again never existed here.
    for (TetId x : t.outcome.removed)
        if (t.patch.tet_existed(x)) out.removed.push_back(x);
    for (TetId x : t.outcome.created) {
        const TetId h = t.patch.tet_handle(x);
        if (h != kNone) out.created.push_back(h);
    }
    OpStatistics& stats = *spec.commit_context().stats;
    for (int k = 0; k < static_cast<int>(OpKind::count); ++k) stats.ops[k].successes += t.successes[k];
    return true;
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

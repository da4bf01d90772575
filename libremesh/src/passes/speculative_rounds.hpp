#pragma once
// Deterministic parallel execution of a pass over a candidate list (docs/parallel.md "Speculative rounds"): speculate in parallel, commit in
// order (internal header).
//
// The candidates are processed in rounds of kSpeculativeRound (a constant,
// never derived from the thread count):
// 1. Test phase (parallel). Every candidate of the round is attempted on a
//    mesh in the round-start state — thread 0 on the mesh itself, thread k on
//    a private copy — inside a journal checkpoint that is always rolled back
//    (rollback is bit-identical, tet_mesh.hpp). The test records whether the
//    operation would succeed and its region: the vertices it read or wrote.
// 2. Commit phase (the calling thread, in queue order). A candidate whose
//    region contains a vertex that an earlier commit of this round changed
//    ("dirty") is deferred: appended to the queue and tested again in a later
//    round on the new state (at most kMaxDeferrals times; after that it is
//    committed or dropped on its stale test like any clean one). Otherwise
//    the pass's commit callback runs: a failed test is dropped, a successful
//    one is performed for real without repeating its search: smoothing
//    applies the recorded position, the other passes replay the change the
//    test recorded (MeshPatch, core/mesh_patch.hpp) when nothing around it
//    changed, and re-run the operation on the mesh otherwise
//    (apply_speculative_test, run_operations).
// 3. Sync. At the start of the next test phase the helpers bring their copies
//    to the new state by copying the elements the mesh journalled during the
//    commit phase (TetMesh::assign_changes), then test.
//
// Everything a round does is a function of the round-start state and the
// queue order only, so the result is bit-identical for any thread count
// including 1 (which runs the same rounds, testing on the mesh itself).
// It differs from the purely sequential pass: a candidate is decided on the
// round-start state unless an earlier commit touched its region, and
// deferred candidates move to the end of the queue.
//
// Statistics (OpStatistics): the test phase counts into per-thread counters
// and the commit phase into its own; end() adds to ctx.stats, per kind,
// attempts = test attempts (each test is one attempt, retests of deferred
// candidates included), successes = commit successes (what the mesh really
// got), seconds = test + commit seconds; ring_limit_hits from the tests.
// Attempts and successes are therefore the same for every thread count.
// Logging: the test phase runs with a null logger (only the calling thread
// logs, from the commit phase). ctx.accept and ctx.size_limits are called
// from several threads at once and must be thread-safe (the library's are:
// the dynamic mesher's accept is pure, SizeLimits counts rejections
// atomically; rejections counted during tests are real attempts too).
#include "core/mesh_patch.hpp"
#include "ops/operation.hpp"

#include <remesh/parallel.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <type_traits>
#include <vector>

namespace remesh {

/// Candidates per round: large enough that a round's test phase (milliseconds)
/// amortizes the barrier and the sync, small enough that few candidates see a
/// neighbour committed earlier in their round.
constexpr long kSpeculativeRound = 512;
/// Passes over fewer candidates run the sequential code (nested passes,
/// dynamic repair on small sets, meshes of a few thousand tets, where a pass
/// takes milliseconds and rounds would cover much of the mesh): the same
/// threshold for every thread count.
constexpr long kSpeculativeMinCandidates = 4096;
/// Smallest round (on small candidate lists): enough work for the threads.
constexpr long kMinRound = 32;
/// A candidate is deferred at most this many times.
constexpr int kMaxDeferrals = 3;

/// Reusable state of speculative rounds: the per-thread mesh copies (made
/// once, re-synced after each round, fully re-copied at the start of each
/// pass because the mesh may have changed in between) and counters. One per
/// schedule; not thread-safe itself (used from the calling thread).
class SpeculativeRounds {
public:
    SpeculativeRounds() = default;
    SpeculativeRounds(const SpeculativeRounds&) = delete;
    SpeculativeRounds& operator=(const SpeculativeRounds&) = delete;

    /// Starts a pass on `mesh`: resolves ctx.threads, brings the
    /// copies to mesh's state, resets the counters.
    void begin(TetMesh& mesh, const OpContext& ctx);
    /// Ends the pass: adds the counters to ctx.stats (see the header comment)
    /// and logs the pass's timing at debug level (calling thread).
    void end(const OpContext& ctx);

    int threads() const { return m_threads; }
    /// Context of the commit phase: ctx with the commit counters.
    const OpContext& commit_context() const { return m_commit_ctx; }

    /// Runs the rounds over items 0..n-1, in the order of a hash of the
    /// item index (deferred ones appended). Candidate lists come sorted by
    /// handle, and consecutive handles are mostly neighbours: a round of them
    /// would defer most of its candidates; hashed, a round is spread over the
    /// mesh. Each round's slots are 0..round-1.
    ///   bool test(TetMesh& m, const OpContext& c, int thread, long item, long slot,
    ///             std::vector<VertexId>& region)
    ///     attempts the item on m (the mesh or a copy, already inside a
    ///     checkpoint that run() rolls back after test returns; test may read
    ///     m's changed state before returning); returns success and fills
    ///     region (cleared before the call). Called concurrently.
    ///   bool commit(long item, long slot, bool ok, bool stale,
    ///               std::vector<VertexId>& touched)
    ///     called in queue order on the calling thread for every item not
    ///     deferred; stale = the region is dirty (only after kMaxDeferrals).
    ///     Performs the item on the mesh with commit_context(); returns true
    ///     if the mesh changed, and then appends the vertices of the tets it
    ///     created or changed to touched (cleared before the call).
    /// `round` = candidates per round (a constant of the pass; a smaller one,
    /// min(round, max(n / 64, kMinRound)), on short lists).
    template <class Test, class Commit>
    void run(TetMesh& mesh, long n, Test&& test, Commit&& commit, long round = kSpeculativeRound);

    /// Work of the pass so far, for the end() debug line and the benchmarks:
    /// wall seconds of the test phases (parallel) and of the commit phases
    /// and syncs (serial), rounds run, candidates deferred.
    struct Timing {
        double test_seconds = 0.0, serial_seconds = 0.0;
        long rounds = 0, candidates = 0, deferrals = 0;
        long helper_tests = 0;  ///< tests run by threads other than the calling one (varies with timing)
        /// Successful clean tests committed by replaying their change, and
        /// successful tests whose commit re-ran the operation (run_operations).
        long replayed = 0, reruns = 0;
    };
    const Timing& timing() const { return m_timing; }

    /// True if a vertex of `vertices` is dirty: a commit of the current round
    /// changed a tet containing it (for a commit callback).
    bool dirty(const std::vector<VertexId>& vertices) const;
    /// Counts a commit of a successful test (Timing::replayed / reruns).
    void count_commit(bool replayed) { ++(replayed ? m_timing.replayed : m_timing.reruns); }

    /// The copies equal the mesh (tests: TetMesh::bit_identical).
    bool copies_in_sync(const TetMesh& mesh) const;

private:
    using TestFn = std::function<bool(TetMesh&, const OpContext&, int, long, long, std::vector<VertexId>&)>;
    using CommitFn = std::function<bool(long, long, bool, bool, std::vector<VertexId>&)>;
    struct PassRun;  // the state a pass's lead and helpers share (speculative_rounds.cpp)
    void run_impl(TetMesh& mesh, long n, long round, const TestFn& test, const CommitFn& commit);
    void lead(PassRun& run, int team);
    void help(PassRun& run, int thread);
    void test_round(PassRun& run, int thread);
    void close_commits(PassRun& run);
    void test_slot(TetMesh& mesh, const TestFn& test, int thread, std::size_t pos, long slot);
    bool commit_round(TetMesh& mesh, const CommitFn& commit, std::size_t pos, long count);

    struct alignas(64) ThreadState {
        OpStatistics stats;
        OpContext ctx;
    };
    TetMesh& test_mesh(TetMesh& mesh, int thread) { return thread == 0 ? mesh : *m_copies[thread - 1]; }
    void initial_queue(long n);
    void mark(const std::vector<VertexId>& vertices);
    void clear_marks();

    Timing m_timing;
    int m_threads = 1;
    std::vector<std::unique_ptr<TetMesh>> m_copies;  // threads 1..n-1
    std::vector<ThreadState> m_thread;
    OpStatistics m_commit_stats;
    OpContext m_commit_ctx;
    // Per round.
    std::vector<char> m_ok;
    std::vector<std::exception_ptr> m_error;
    std::vector<std::vector<VertexId>> m_region;
    std::vector<char> m_dirty;       // per vertex handle
    std::vector<VertexId> m_marked;  // handles set in m_dirty
    std::vector<VertexId> m_touched;
    struct Item {
        long index;
        int deferrals;
    };
    std::vector<Item> m_queue;
};

/// Appends the vertices of o's created tets that are alive: the region an
/// operation changed (every vertex of a removed tet is a vertex of a created
/// one, or was removed and is in the operation's own region).
void append_created_vertices(const TetMesh& mesh, const OpOutcome& o, std::vector<VertexId>& out);

/// What a successful test of run_operations leaves for its commit.
struct SpeculativeTest {
    OpOutcome outcome;  ///< handles on the test mesh
    MeshPatch patch;    ///< the change, replayable on the mesh (core/mesh_patch.hpp)
    std::array<long, static_cast<int>(OpKind::count)> successes{};  ///< counted by the test, nested ones included
};

/// Commits a successful test by replaying its patch, if that is the change a
/// re-run on the mesh would make: the test is not stale, and every vertex of
/// the tets the change removes or creates, and every vertex it writes, is
/// clean (no commit of this round touched a tet containing it), so their
/// stars — all the attempt read and wrote — are as at the round start;
/// MeshPatch::matches confirms the written elements. Fills `out` with the
/// outcome on the mesh (created handles translated, handles the test created
/// and removed again dropped), adds the test's success counts to the commit
/// statistics, returns true. Otherwise returns false (nothing changed) and
/// the caller re-runs the operation.
bool apply_speculative_test(TetMesh& mesh, SpeculativeRounds& spec, SpeculativeTest& t, bool stale, OpOutcome& out);

/// Calls a commit callback of run_operations with the candidate's index if
/// it takes one (on_commit(i, outcome)), else with the outcome alone.
template <class OnCommit>
void notify_commit(OnCommit& on_commit, long i, const OpOutcome& out) {
    if constexpr (std::is_invocable_v<OnCommit&, long, const OpOutcome&>)
        on_commit(i, out);
    else
        on_commit(out);
}

/// A pass over items 0..n-1 whose operation is op(mesh, item, ctx) ->
/// OpOutcome (it must leave the mesh unchanged when it fails), with
/// on_commit(outcome), or on_commit(item, outcome), called for every change: sequentially in item order
/// without `spec` or below min_candidates items, else in speculative rounds.
/// region_of(m, item, region) names the item's own vertices (an edge's two,
/// a face's three, a tet's four): whatever changes a tet or a position the
/// attempt reads also changes a tet containing them, so an earlier commit
/// marks them dirty and the candidate is deferred (for operations that read
/// further, e.g. insertion's growing cavity, this is a heuristic). A clean
/// successful test is committed by replaying the change it recorded
/// (apply_speculative_test) — the operation's search is not repeated —
/// unless the change's own neighbourhood was touched this round; then, and
/// for stale tests, the commit re-runs the operation on the mesh (a stale
/// test result is then used for the decision to try, never an invalid change).
template <class Op, class Region, class OnCommit>
void run_operations(TetMesh& mesh, long n, const OpContext& ctx, SpeculativeRounds* spec, Op&& op,
                    Region&& region_of, OnCommit&& on_commit, long min_candidates = kSpeculativeMinCandidates,
                    long round = kSpeculativeRound) {
    if (!spec || n < min_candidates) {
        for (long i = 0; i < n; ++i) {
            if (stop_requested(ctx, i)) break;
            const OpOutcome out = op(mesh, i, ctx);
            if (out.changed) notify_commit(on_commit, i, out);
        }
        return;
    }
    spec->begin(mesh, ctx);
    std::vector<SpeculativeTest> tests(static_cast<std::size_t>(round));  // per slot
    auto test = [&](TetMesh& m, const OpContext& c, int, long i, long slot, std::vector<VertexId>& region) {
        region_of(m, i, region);
        SpeculativeTest& t = tests[static_cast<std::size_t>(slot)];
        std::array<long, static_cast<int>(OpKind::count)> before{};
        for (int k = 0; k < static_cast<int>(OpKind::count); ++k) before[k] = c.stats->ops[k].successes;
        const Checkpoint cp = m.checkpoint();  // inside run()'s, which rolls the test back
        t.outcome = op(m, i, c);
        if (t.outcome.changed) {
            t.patch.record(m, cp);
            for (int k = 0; k < static_cast<int>(OpKind::count); ++k) t.successes[k] = c.stats->ops[k].successes - before[k];
        }
        m.commit(cp);
        return t.outcome.changed;
    };
    auto commit = [&](long i, long slot, bool ok, bool stale, std::vector<VertexId>& changed) {
        if (!ok) return false;
        OpOutcome out;
        if (!apply_speculative_test(mesh, *spec, tests[static_cast<std::size_t>(slot)], stale, out)) {
            out = op(mesh, i, spec->commit_context());
            if (!out.changed) return false;
        }
        append_created_vertices(mesh, out, changed);
        notify_commit(on_commit, i, out);
        return true;
    };
    spec->run(mesh, n, test, commit, round);
    spec->end(ctx);
}

template <class Test, class Commit>
void SpeculativeRounds::run(TetMesh& mesh, long n, Test&& test, Commit&& commit, long round) {
    run_impl(mesh, n, round, TestFn(std::forward<Test>(test)), CommitFn(std::forward<Commit>(commit)));
}

}  // namespace remesh

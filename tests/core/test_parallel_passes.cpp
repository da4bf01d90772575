// Deterministic parallel passes (speculative rounds,
// src/ops/speculative_rounds.hpp): each pass and a whole improve_mesh run give
// bit-identical meshes and identical operation counts at 1, 2 and 3 threads;
// the mesh stays valid and its worst quality never falls; the per-thread
// copies end in sync with the mesh.
#include <catch2/catch.hpp>

#include "core/mesh_patch.hpp"
#include "core/tet_mesh_internals.hpp"
#include "dynamic/dynamic_schedule.hpp"
#include "ops/edge_contraction.hpp"
#include "ops/smoothing_pass.hpp"
#include "ops/speculative_rounds.hpp"
#include "ops/topological_pass.hpp"
#include "ops/vertex_insertion.hpp"
#include "support/test_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <array>
#include <functional>
#include <string>
#include <tuple>

using namespace remesh;

namespace {

const int kThreadCounts[] = {1, 2, 3};

// A jittered Kuhn cube (n = 14: 3,375 vertices, 16,464 tets), classified:
// enough candidates for every pass to use the rounds.
TetMesh jittered_cube(int n, unsigned seed) {
    TetMesh m = TetMesh::from_data(test::jittered_kuhn_cube(n, seed), nullptr, 1);
    classify_boundary(m);
    return m;
}

double worst(const TetMesh& m) {
    double w = 1e300;
    for (TetId t : test::alive_tets(m)) w = std::min(w, tet_quality(m, t, QualityOptions{}));
    return w;
}

// The worst `fraction` of the tets, ascending handle.
std::vector<TetId> worst_tets(const TetMesh& m, double fraction) {
    std::vector<std::pair<double, TetId>> q;
    for (TetId t : test::alive_tets(m)) q.push_back({tet_quality(m, t, QualityOptions{}), t});
    std::sort(q.begin(), q.end());
    std::vector<TetId> out;
    for (std::size_t i = 0; i < q.size() * fraction; ++i) out.push_back(q[i].second);
    std::sort(out.begin(), out.end());
    return out;
}

struct PassRun {
    TetMesh mesh;
    std::vector<TetId> result;
    OpStatistics stats;
};

using Pass = std::function<std::vector<TetId>(TetMesh&, const OpContext&, SpeculativeRounds&)>;

// Runs `pass` on a copy of `start` at each thread count; checks validity,
// monotone worst quality and synced copies; compares with the 1-thread run.
void check_deterministic(const TetMesh& start, const Pass& pass, bool expect_change = true) {
    std::vector<PassRun> runs;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        PassRun r{start, {}, {}};
        OpContext ctx;
        ctx.quality.threads = threads;
        ctx.stats = &r.stats;
        SpeculativeRounds spec;
        r.result = pass(r.mesh, ctx, spec);
        const CheckReport rep = check_mesh(r.mesh);
        INFO(rep.to_string());
        REQUIRE(rep.ok());
        CHECK(r.mesh.journal_depth() == 0);
        CHECK(worst(r.mesh) >= worst(start));
        CHECK(spec.threads() == threads);
        CHECK(spec.copies_in_sync(r.mesh));
        runs.push_back(std::move(r));
    }
    if (expect_change) CHECK_FALSE(runs[0].mesh.bit_identical(start));
    for (std::size_t i = 1; i < runs.size(); ++i) {
        INFO("threads " << kThreadCounts[i] << " vs 1");
        CHECK(runs[i].mesh.bit_identical(runs[0].mesh));
        CHECK(runs[i].result == runs[0].result);
        for (int k = 0; k < static_cast<int>(OpKind::count); ++k) {
            INFO(op_kind_name(static_cast<OpKind>(k)));
            CHECK(runs[i].stats.ops[k].attempts == runs[0].stats.ops[k].attempts);
            CHECK(runs[i].stats.ops[k].successes == runs[0].stats.ops[k].successes);
        }
        CHECK(runs[i].stats.ring_limit_hits == runs[0].stats.ring_limit_hits);
    }
}

// The alive tets as sorted lists of vertex positions, sorted: equal for two
// meshes that differ only in handles.
std::vector<std::array<std::tuple<double, double, double>, 4>> tets_by_position(const TetMesh& m) {
    std::vector<std::array<std::tuple<double, double, double>, 4>> out;
    for (TetId t : test::alive_tets(m)) {
        std::array<std::tuple<double, double, double>, 4> a;
        for (int i = 0; i < 4; ++i) {
            const Vec3& p = m.point(m.tet(t)[i]);
            a[i] = {p.x(), p.y(), p.z()};
        }
        std::sort(a.begin(), a.end());
        out.push_back(a);
    }
    std::sort(out.begin(), out.end());
    return out;
}

// The first operation `op(mesh, tet)` that succeeds on a tet of the worst
// tenth, ascending handle, recorded as a patch on `m` (rolled back). Returns
// the outcome (handles on the recording mesh); `done` receives the mesh after
// the change.
template <class Op>
OpOutcome record_first(TetMesh& m, const Op& op, MeshPatch& patch, TetMesh& done, TetId skip_near = kNone) {
    for (TetId t : worst_tets(m, 0.1)) {
        if (!m.tet_alive(t) || t == skip_near) continue;
        const Checkpoint cp = m.checkpoint();
        OpOutcome o = op(m, t);
        if (o.changed) {
            patch.record(m, cp);
            done = m;
            m.rollback(cp);
            return o;
        }
        m.rollback(cp);
    }
    return {};
}

bool contains_any(const std::vector<VertexId>& xs, const TetVertices& v) {
    for (VertexId x : v)
        if (std::find(xs.begin(), xs.end(), x) != xs.end()) return true;
    return false;
}

}  // namespace

TEST_CASE("MeshPatch replays a recorded change on a mesh in the recording state", "[core][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    OpContext ctx;
    const auto contract = [&](TetMesh& m, TetId t) {
        for (const auto& e : kEdgeVertex) {
            OpOutcome o = contract_edge(m, m.tet(t)[e[0]], m.tet(t)[e[1]], ContractionOptions{}, ctx);
            if (o.changed) return o;
        }
        return OpOutcome{};
    };
    const auto insert = [&](TetMesh& m, TetId t) {  // creates a vertex
        const int before = m.num_vertices();
        insertion_pass(m, {t}, InsertionOptions{}, ctx);
        return m.num_vertices() != before ? OpOutcome{true, {}, {}} : OpOutcome{};
    };
    for (int which = 0; which < 2; ++which) {
        INFO((which == 0 ? "contraction" : "insertion"));
        TetMesh rec = start, done;
        MeshPatch patch;
        const OpOutcome o = which == 0 ? record_first(rec, contract, patch, done) : record_first(rec, insert, patch, done);
        REQUIRE(o.changed);
        REQUIRE(rec.bit_identical(start));  // recording rolled back
        REQUIRE(patch.replayable());
        REQUIRE_FALSE(patch.vertices().empty());
        if (which == 1) CHECK(done.num_vertices() == start.num_vertices() + 1);

        // Same state: the replay gives the recorded mesh up to handles, and
        // rolls back bit-identically (it is journalled).
        TetMesh target = start;
        REQUIRE(patch.matches(target));
        const Checkpoint cp = target.checkpoint();
        patch.apply(target);
        CHECK(check_mesh(target).ok());
        CHECK(target.num_tets() == done.num_tets());
        CHECK(target.num_vertices() == done.num_vertices());
        CHECK(tets_by_position(target) == tets_by_position(done));
        CHECK(worst(target) == worst(done));
        for (TetId x : o.created) {
            const TetId h = patch.tet_handle(x);
            REQUIRE(h != kNone);
            CHECK(target.tet_alive(h));
        }
        for (TetId x : o.removed) CHECK(patch.tet_existed(x));
        target.rollback(cp);
        CHECK(target.bit_identical(start));

        // A conflicting change: a vertex of the patch's neighbourhood moved.
        TetMesh moved = start;
        const VertexId v = patch.vertices().front();
        moved.move_vertex(v, moved.point(v) + Vec3(1e-9, 0, 0));
        CHECK_FALSE(patch.matches(moved));
    }
}

TEST_CASE("MeshPatch replays a change after an unrelated one, with other handles", "[core][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    OpContext ctx;
    // First change: an insertion (creates more tets than it removes, so on a
    // mesh with free slots its new tets get other handles than recorded).
    MeshPatch first, second;
    TetMesh rec = start, done1, done2;
    OpOutcome o1 = record_first(
        rec,
        [&](TetMesh& m, TetId t) {
            const int before = m.num_tets();
            insertion_pass(m, {t}, InsertionOptions{}, ctx);
            return m.num_tets() > before ? OpOutcome{true, {}, {}} : OpOutcome{};
        },
        first, done1);
    REQUIRE(o1.changed);
    REQUIRE(done1.num_tets() > start.num_tets());
    // Second change: a contraction away from the first (no vertex within two
    // edges of the first's neighbourhood), which leaves free tet slots.
    std::vector<VertexId> avoid;
    for (VertexId v : first.vertices()) {
        std::vector<VertexId> nb;
        rec.vertex_neighbors(v, nb);
        avoid.insert(avoid.end(), nb.begin(), nb.end());
        avoid.push_back(v);
    }
    bool found = false;
    for (TetId t : worst_tets(rec, 0.5)) {
        if (found) break;
        if (contains_any(avoid, rec.tet(t))) continue;
        for (const auto& e : kEdgeVertex) {
            const Checkpoint cp = rec.checkpoint();
            const OpOutcome o = contract_edge(rec, rec.tet(t)[e[0]], rec.tet(t)[e[1]], ContractionOptions{}, ctx);
            bool far = o.changed;
            for (TetId c : o.created) far = far && !contains_any(avoid, rec.tet(c));
            if (far) {
                second.record(rec, cp);
                done2 = rec;
            }
            rec.rollback(cp);
            if (far) {
                found = true;
                break;
            }
        }
    }
    REQUIRE(found);
    REQUIRE(done2.num_tets() < start.num_tets());
    // Replay the second change, then the first.
    TetMesh target = start;
    REQUIRE(second.matches(target));
    second.apply(target);
    REQUIRE(first.matches(target));
    first.apply(target);
    const CheckReport rep = check_mesh(target);
    INFO(rep.to_string());
    CHECK(rep.ok());
    CHECK(target.num_tets() == start.num_tets() + (done1.num_tets() - start.num_tets()) +
                                   (done2.num_tets() - start.num_tets()));
    CHECK(target.num_vertices() == start.num_vertices() + 1 - 1);
    CHECK(worst(target) >= worst(start));
    // The first change's new tets took the slots the contraction freed.
    int renamed = 0;
    for (TetId t = 0; t < done1.tet_capacity(); ++t)
        if (done1.tet_alive(t) && (t >= start.tet_capacity() || !start.tet_alive(t))) renamed += first.tet_handle(t) != t;
    CHECK(renamed > 0);
}

TEST_CASE("assign_changes brings a copy to the journalled state bit-identically", "[core][parallel]") {
    TetMesh m = load_mesh(test::data_path("bar_delaunay.node"));
    TetMesh copy;
    TetMeshInternals::assign_state(copy, m);
    REQUIRE(copy.bit_identical(m));
    const Checkpoint cp = m.checkpoint();
    OpContext ctx;
    ContractionOptions co;
    edge_contraction_pass(m, worst_tets(m, 0.2), co, ctx);      // removes vertices and tets
    insertion_pass(m, worst_tets(m, 0.02), InsertionOptions{}, ctx);  // adds some
    REQUIRE_FALSE(copy.bit_identical(m));
    TetMeshInternals::assign_changes(copy, m, cp);
    CHECK(copy.bit_identical(m));
    m.commit(cp);
    CHECK(copy.bit_identical(m));
}

TEST_CASE("parallel smoothing pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = jittered_cube(14, 7);
    check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        SmoothingPass pass;
        pass.remember_converged(true);
        auto r1 = pass.run_all(m, ctx, &spec);
        auto r2 = pass.run_all(m, ctx, &spec);  // exercises the converged memo
        CHECK(r1.moved > 0);
        CHECK(r2.attempted <= r1.attempted);
        std::vector<TetId> out = r1.tets;
        out.push_back(-1);
        out.insert(out.end(), r2.tets.begin(), r2.tets.end());
        out.push_back(static_cast<TetId>(r1.moved));
        out.push_back(static_cast<TetId>(r2.moved));
        return out;
    });
}

TEST_CASE("parallel topological pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    for (const char* name : {"bar_delaunay.node", "lshape_delaunay.node"}) {
        INFO(name);
        const TetMesh start = load_mesh(test::data_path(name));
        check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
            return topological_pass(m, test::alive_tets(m), ctx, TopologicalPassOptions{}, &spec);
        });
    }
}

TEST_CASE("parallel contraction pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    check_deterministic(start, [](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        auto K = edge_contraction_pass(m, test::alive_tets(m), ContractionOptions{}, ctx, &spec);
        // Most commits replay the tested change (the rest re-run it).
        CHECK(spec.timing().replayed > spec.timing().reruns);
        return K;
    });
}

TEST_CASE("parallel insertion pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    const std::vector<TetId> K = worst_tets(start, 0.04);  // 276 tets
    REQUIRE(static_cast<long>(K.size()) >= kInsertionSpeculativeMin);
    check_deterministic(start, [&K](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        return insertion_pass(m, K, InsertionOptions{}, ctx, &spec);
    });
}

TEST_CASE("improve_mesh: same mesh, passes and counts for 1, 2, 3 threads", "[schedule][parallel]") {
    const TetMesh start = jittered_cube(12, 11);
    std::vector<TetMesh> meshes;
    std::vector<ImproveResult> results;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        TetMesh m = start;
        ImproveOptions o;
        o.quality.threads = threads;
        o.pass_scheduling = PassScheduling::speculative;
        o.check_each_pass = true;
        o.max_rounds = 2;
        ImproveResult r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        meshes.push_back(std::move(m));
        results.push_back(std::move(r));
    }
    for (std::size_t i = 1; i < meshes.size(); ++i) {
        INFO("threads " << kThreadCounts[i] << " vs 1");
        CHECK(meshes[i].bit_identical(meshes[0]));
        REQUIRE(results[i].passes.size() == results[0].passes.size());
        for (std::size_t p = 0; p < results[0].passes.size(); ++p) {
            CHECK(results[i].passes[p].name == results[0].passes[p].name);
            CHECK(results[i].passes[p].worst_quality == results[0].passes[p].worst_quality);
            CHECK(results[i].passes[p].tets == results[0].passes[p].tets);
        }
        REQUIRE(results[i].operations.size() == results[0].operations.size());
        for (std::size_t k = 0; k < results[0].operations.size(); ++k) {
            CHECK(results[i].operations[k].name == results[0].operations[k].name);
            CHECK(results[i].operations[k].attempts == results[0].operations[k].attempts);
            CHECK(results[i].operations[k].successes == results[0].operations[k].successes);
        }
    }
}

TEST_CASE("improve_mesh: automatic pass scheduling picks the rounds by mesh size only", "[schedule][parallel]") {
    // jittered_cube(12, 11): 8640 tets. The choice must follow the starting
    // tet count against speculative_min_tets, at any thread count.
    const TetMesh start = jittered_cube(12, 11);
    auto run = [&](PassScheduling mode, long min_tets, int threads) {
        TetMesh m = start;
        ImproveOptions o;
        o.quality.threads = threads;
        o.pass_scheduling = mode;
        o.speculative_min_tets = min_tets;
        o.max_rounds = 1;
        const ImproveResult r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        CHECK(check_mesh(m).ok());
        return m;
    };
    const TetMesh sequential = run(PassScheduling::sequential, 0, 2);
    const TetMesh speculative = run(PassScheduling::speculative, 0, 2);
    REQUIRE_FALSE(sequential.bit_identical(speculative));  // the two paths differ here, so the test can tell
    for (int threads : {1, 2}) {
        INFO("threads " << threads);
        CHECK(run(PassScheduling::automatic, start.num_tets(), threads).bit_identical(speculative));
        CHECK(run(PassScheduling::automatic, start.num_tets() + 1, threads).bit_identical(sequential));
    }
    ImproveOptions bad;
    bad.speculative_min_tets = -1;
    TetMesh m = start;
    CHECK_THROWS_AS(improve_mesh(m, bad), OptionError);
}

TEST_CASE("dynamic repair in speculative rounds: same mesh and counts for 1, 2, 3 threads", "[dynamic][parallel]") {
    // bar_delaunay as input: several hundred tets outside [25°, 145°], each
    // repaired by its own ImproveTet (Listing 8.1).
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    DynamicScheduleOptions opt;
    opt.bound.min_angle = 25.0 * M_PI / 180.0;
    opt.bound.max_angle = 145.0 * M_PI / 180.0;
    opt.insert.smoothing = opt.smooth;
    opt.contract.smoothing = opt.smooth;
    REQUIRE(static_cast<long>(opt.bound.bad_tets(start, test::alive_tets(start)).size()) >= kInsertionSpeculativeMin);
    long bad_after = -1;
    check_deterministic(start, [&](TetMesh& m, const OpContext& ctx, SpeculativeRounds& spec) {
        const DynamicScheduleResult r = dynamic_improve_mesh(m, opt, ctx, &spec);
        CHECK(r.repaired > 0);
        CHECK(r.attempted == r.repaired + r.failed);
        bad_after = static_cast<long>(opt.bound.bad_tets(m, test::alive_tets(m)).size());
        CHECK(bad_after < r.bad_before);
        // The counts as the pass result: compared across thread counts too.
        return std::vector<TetId>{static_cast<TetId>(r.bad_before), static_cast<TetId>(r.attempted),
                                  static_cast<TetId>(r.repaired), static_cast<TetId>(r.failed),
                                  static_cast<TetId>(bad_after)};
    });
    // The sequential repair (no rounds) is valid too and takes another path.
    TetMesh seq = start;
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    const DynamicScheduleResult r = dynamic_improve_mesh(seq, opt, ctx, nullptr);
    CHECK(check_mesh(seq).ok());
    CHECK(r.repaired > 0);
}

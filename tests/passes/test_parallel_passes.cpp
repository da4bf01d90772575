// Deterministic parallel passes (speculative rounds): each pass gives
// bit-identical meshes and identical operation counts at 1, 2 and 3 threads;
// the mesh stays valid, its worst quality never falls, and the per-thread
// copies end in sync with the mesh.
#include <catch2/catch.hpp>

#include "support/parallel_checks.hpp"
#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "passes/contraction_pass.hpp"
#include "passes/smoothing_pass.hpp"
#include "passes/topological_pass.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/mesh_io.hpp>

using namespace remesh;
using remesh::test::check_deterministic;
using remesh::test::worst_tets;

TEST_CASE("parallel smoothing pass: same mesh and counts for 1, 2, 3 threads", "[ops][parallel]") {
    const TetMesh start = test::classified_jittered_cube(14, 7);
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

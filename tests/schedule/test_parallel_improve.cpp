// The static schedule in speculative rounds: the same mesh, passes and
// counts for any thread count, and the automatic choice of the rounds.
#include <catch2/catch.hpp>

#include "support/parallel_checks.hpp"
#include "support/test_support.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>

using namespace remesh;
using remesh::test::kThreadCounts;

TEST_CASE("improve_mesh: same mesh, passes and counts for 1, 2, 3 threads", "[schedule][parallel]") {
    const TetMesh start = test::classified_jittered_cube(12, 11);
    std::vector<TetMesh> meshes;
    std::vector<ImproveResult> results;
    for (int threads : kThreadCounts) {
        INFO("threads " << threads);
        TetMesh m = start;
        ImproveOptions o;
        o.parallel.threads = threads;
        o.parallel.scheduling = PassScheduling::speculative;
        o.check_each_pass = true;
        o.advanced.max_rounds = 2;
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
    // test::classified_jittered_cube(12, 11): 8640 tets. The choice must follow the starting
    // tet count against speculative_min_tets, at any thread count.
    const TetMesh start = test::classified_jittered_cube(12, 11);
    auto run = [&](PassScheduling mode, long min_tets, int threads) {
        TetMesh m = start;
        ImproveOptions o;
        o.parallel.threads = threads;
        o.parallel.scheduling = mode;
        o.parallel.speculative_min_tets = min_tets;
        o.advanced.max_rounds = 1;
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
    bad.parallel.speculative_min_tets = -1;
    TetMesh m = start;
    CHECK_THROWS_AS(improve_mesh(m, bad), OptionError);
}

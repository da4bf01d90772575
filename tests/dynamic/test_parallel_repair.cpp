// The dynamic repair (Listing 8.1) in speculative rounds: the same mesh and
// counts for any thread count.
#include <catch2/catch.hpp>

#include "support/parallel_checks.hpp"
#include "support/test_support.hpp"

#include "dynamic/dynamic_schedule.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

using namespace remesh;
using remesh::test::check_deterministic;

TEST_CASE("dynamic repair in speculative rounds: same mesh and counts for 1, 2, 3 threads", "[dynamic][parallel]") {
    // bar_delaunay as input: several hundred tets outside [25°, 145°], each
    // repaired by its own ImproveTet (Listing 8.1).
    const TetMesh start = load_mesh(test::data_path("bar_delaunay.node"));
    DynamicScheduleOptions opt;
    opt.bound.min_angle = 25.0 * M_PI / 180.0;
    opt.bound.max_angle = 145.0 * M_PI / 180.0;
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

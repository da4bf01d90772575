#include <catch2/catch.hpp>

#include "ops/operation.hpp"
#include "support/test_support.hpp"

#include <remesh/mesh_check.hpp>

using namespace remesh;

TEST_CASE("try_replace_tets refuses what replace_tets would throw on, mesh untouched", "[ops][operation]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(2));
    const TetMesh before = m;
    OpContext ctx;
    std::vector<TetId> created = {42};
    // One tet cannot fill the cavity of two: replace_tets throws, the
    // operation-level wrapper refuses and leaves the mesh (and journal) as it was.
    const Checkpoint cp = m.checkpoint();
    CHECK_FALSE(try_replace_tets(m, {0, 1}, {m.tet(0)}, created, ctx));
    m.rollback(cp);
    CHECK(created.empty());
    CHECK(m.bit_identical(before));
    CHECK(check_mesh(m).ok());
    // A valid replacement (the same tets) still goes through.
    std::vector<TetVertices> same = {m.tet(0), m.tet(1)};
    CHECK(try_replace_tets(m, {0, 1}, same, created, ctx));
    CHECK(created.size() == 2);
    CHECK(check_mesh(m).ok());
}

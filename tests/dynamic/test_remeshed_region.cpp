// find_remeshed_region (src/dynamic/remeshed_region.hpp): from the journal of
// a step, the tets it replaced or reshaped (old) and the tets it created or
// reshaped (new), the moved vertices and their old positions.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "dynamic/remeshed_region.hpp"
#include "ops/face_removal.hpp"

#include <remesh/boundary.hpp>

#include <algorithm>

using namespace remesh;

namespace {

TetMesh jittered() {
    TetMesh m = TetMesh::from_data(test::jittered_kuhn_cube(3, 5));
    classify_boundary(m);
    return m;
}

VertexId an_interior_vertex(const TetMesh& m) {
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v) && !m.is_boundary_vertex(v)) return v;
    return kNone;
}

}  // namespace

TEST_CASE("remeshed region: nothing changed, nothing remeshed", "[dynamic][region]") {
    TetMesh m = jittered();
    const Checkpoint cp = m.checkpoint();
    const RemeshedRegion r = find_remeshed_region(m, m.changes_since(cp));
    CHECK(r.empty());
    CHECK(r.moved_vertices.empty());
    m.commit(cp);
}

TEST_CASE("remeshed region: a moved vertex reshapes its star, creates nothing", "[dynamic][region]") {
    TetMesh m = jittered();
    const VertexId v = an_interior_vertex(m);
    REQUIRE(v != kNone);
    std::vector<TetId> star;
    m.vertex_star(v, star);
    std::sort(star.begin(), star.end());
    const Vec3 before = m.point(v);
    const Checkpoint cp = m.checkpoint();
    m.move_vertex(v, before + Vec3(1e-3, -2e-3, 1e-3));
    const RemeshedRegion r = find_remeshed_region(m, m.changes_since(cp));
    CHECK(r.new_tets == star);
    CHECK(std::all_of(r.new_created.begin(), r.new_created.end(), [](std::uint8_t c) { return c == 0; }));
    CHECK(r.old_tets.size() == star.size());
    std::vector<TetId> old = r.old_handles;
    std::sort(old.begin(), old.end());
    CHECK(old == star);
    CHECK(r.moved_vertices == std::vector<VertexId>{v});
    CHECK(r.old_point(m, v) == before);
    const VertexId other = v == 0 ? 1 : 0;
    CHECK(r.old_point(m, other) == m.point(other));  // untouched: its current position
    m.commit(cp);
}

TEST_CASE("remeshed region: a flip's old and new tets, flagged as created", "[dynamic][region]") {
    TetMesh m = jittered();
    OpContext ctx;
    ctx.require_improvement = false;
    const Checkpoint cp = m.checkpoint();
    OpOutcome o;
    for (TetId t : test::alive_tets(m)) {
        for (int f = 0; f < 4 && !o.changed; ++f)
            if (!m.is_boundary_face(t, f)) o = remove_face(m, t, f, ctx);
        if (o.changed) break;
    }
    REQUIRE(o.changed);
    const RemeshedRegion r = find_remeshed_region(m, m.changes_since(cp));
    std::vector<TetId> created = o.created;
    std::sort(created.begin(), created.end());
    CHECK(r.new_tets == created);
    CHECK(std::all_of(r.new_created.begin(), r.new_created.end(), [](std::uint8_t c) { return c == 1; }));
    CHECK(r.old_tets.size() == o.removed.size());
    CHECK(r.moved_vertices.empty());  // a flip moves no vertex
    // The old tets are the removed ones, with their vertices at the start.
    double old_volume = 0.0, new_volume = 0.0;
    for (const TetVertices& tv : r.old_tets)
        old_volume += signed_volume(m.point(tv[0]), m.point(tv[1]), m.point(tv[2]), m.point(tv[3]));
    for (TetId t : r.new_tets) new_volume += m.volume(t);
    CHECK(new_volume == Approx(old_volume).epsilon(1e-12));
    m.commit(cp);
}

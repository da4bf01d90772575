// MeshPatch (src/core/mesh_patch.hpp) and TetMesh's state copies: the
// replay and copy primitives behind the speculative rounds.
#include <catch2/catch.hpp>

#include "support/parallel_checks.hpp"
#include "support/test_support.hpp"

#include "core/mesh_patch.hpp"
#include "core/tet_mesh_internals.hpp"
#include "ops/edge_contraction.hpp"
#include "passes/contraction_pass.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <array>
#include <tuple>

using namespace remesh;
using remesh::test::worst;
using remesh::test::worst_tets;

namespace {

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

// TopologicalPass (§4.2.2, Listing 4.2) and a randomized stress test of the
// topological operations on the small corpus.
#include <catch2/catch.hpp>

#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "ops/topo_checks.hpp"
#include "passes/topological_pass.hpp"
#include "support/test_support.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <random>

using namespace remesh;
using namespace remesh::test;

namespace {

TetId random_alive_tet(const TetMesh& m, std::mt19937& rng) {
    std::uniform_int_distribution<TetId> T(0, m.tet_capacity() - 1);
    for (;;) {
        const TetId t = T(rng);
        if (m.tet_alive(t)) return t;
    }
}

// The worst `count` tets of the mesh.
std::vector<TetId> worst_tets(const TetMesh& m, size_t count) {
    std::vector<std::pair<double, TetId>> q;
    for (TetId t : alive_tets(m)) q.push_back({tet_quality(m, t, QualityOptions{}), t});
    std::sort(q.begin(), q.end());
    std::vector<TetId> out;
    for (size_t i = 0; i < count && i < q.size(); ++i) out.push_back(q[i].second);
    std::sort(out.begin(), out.end());
    return out;
}

void check_pass_on_whole_mesh(const std::string& name) {
    TetMesh mesh = load_mesh(data_path(name));
    const TetMesh before = mesh;
    const double vol = total_volume(mesh), worst = worst_quality(mesh);
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    const Checkpoint outer = mesh.checkpoint();
    const std::vector<TetId> K2 = topological_pass(mesh, alive_tets(mesh), ctx);
    const auto rep = check_mesh(mesh);
    INFO(name << "\n" << rep.to_string());
    CHECK(rep.ok());
    CHECK(worst_quality(mesh) > worst);
    CHECK(total_volume(mesh) == Approx(vol).epsilon(1e-12));
    CHECK(same_boundary_point_set(before, mesh));
    CHECK(K2 == alive_tets(mesh));  // K = every tet, so K' is the whole mesh
    long successes = 0;
    for (const OpCounter& c : stats.ops) successes += c.successes;
    CHECK(successes > 0);
    CHECK(stats[OpKind::edge_removal].attempts > 0);
    CHECK(stats[OpKind::edge_removal].seconds > 0);
    CHECK(stats[OpKind::face_removal].attempts + stats[OpKind::multi_face_removal].attempts > 0);
    mesh.rollback(outer);
    CHECK(mesh.bit_identical(before));
}

}  // namespace

TEST_CASE("TopologicalPass over all tets improves rand1 and cube1k", "[ops][topological_pass]") {
    check_pass_on_whole_mesh("rand1");
    check_pass_on_whole_mesh("cube1k");
}

TEST_CASE("TopologicalPass on a subset returns surviving and created tets", "[ops][topological_pass]") {
    TetMesh mesh = load_mesh(data_path("rand1"));
    const TetMesh before = mesh;
    const std::vector<TetId> K = worst_tets(mesh, 40);
    OpContext ctx;
    const std::vector<TetId> K2 = topological_pass(mesh, K, ctx);
    REQUIRE(check_mesh(mesh).ok());
    CHECK(std::is_sorted(K2.begin(), K2.end()));
    for (TetId t : K2) CHECK(mesh.tet_alive(t));
    // Every alive tet outside K' is an untouched original tet that was not in K.
    for (TetId t : alive_tets(mesh)) {
        if (std::binary_search(K2.begin(), K2.end(), t)) continue;
        CHECK_FALSE(std::binary_search(K.begin(), K.end(), t));
        CHECK(before.tet_alive(t));
        CHECK(before.tet(t) == mesh.tet(t));
    }
    // The worst tet of K' beats the worst tet of K (Listing 4.2 bookkeeping).
    double wk = 1e9, wk2 = 1e9;
    for (TetId t : K) wk = std::min(wk, tet_quality(before, t, QualityOptions{}));
    for (TetId t : K2) wk2 = std::min(wk2, tet_quality(mesh, t, QualityOptions{}));
    CHECK(wk2 > wk);
}

TEST_CASE("TopologicalPass options disable operations", "[ops][topological_pass]") {
    TetMesh mesh = load_mesh(data_path("rand1"));
    const TetMesh before = mesh;
    OpStatistics stats;
    OpContext ctx;
    ctx.stats = &stats;
    TopologicalPassOptions off;
    off.edge_removal = off.boundary_edge_removal = off.face_removal = off.flip_22 = false;
    const std::vector<TetId> all = alive_tets(mesh);
    CHECK(topological_pass(mesh, all, ctx, off) == all);
    CHECK(mesh.bit_identical(before));
    for (const OpCounter& c : stats.ops) CHECK(c.attempts == 0);

    TopologicalPassOptions faces_only;
    faces_only.edge_removal = faces_only.boundary_edge_removal = false;
    faces_only.multi_face_removal = false;
    topological_pass(mesh, all, ctx, faces_only);
    CHECK(check_mesh(mesh).ok());
    CHECK(stats[OpKind::edge_removal].attempts == 0);
    CHECK(stats[OpKind::multi_face_removal].attempts == 0);
    CHECK(stats[OpKind::face_removal].attempts > 0);
}

TEST_CASE("repeated TopologicalPass never worsens the worst tet", "[ops][topological_pass]") {
    TetMesh mesh = load_mesh(data_path("octopus"));
    const double vol = total_volume(mesh);
    const TetMesh original = mesh;
    OpContext ctx;
    double worst = worst_quality(mesh);
    for (int pass = 0; pass < 4; ++pass) {
        topological_pass(mesh, alive_tets(mesh), ctx);
        const double w = worst_quality(mesh);
        CHECK(w >= worst);
        worst = w;
    }
    CHECK(check_mesh(mesh).ok());
    CHECK(total_volume(mesh) == Approx(vol).epsilon(1e-12));
    CHECK(same_boundary_point_set(original, mesh));
}

TEST_CASE("random topological operations keep every corpus mesh valid", "[ops][stress]") {
    for (const std::string& name : small_corpus()) {
        TetMesh mesh = load_mesh(data_path(name));
        const TetMesh original = mesh;
        const double vol = total_volume(mesh);
        std::mt19937 rng(20240611);
        std::uniform_real_distribution<double> U(0, 1);
        OpStatistics stats;
        OpContext ctx;
        ctx.stats = &stats;
        // Reject 10% of the otherwise accepted operations (exercises the rollback path).
        ctx.accept = [&](const TetMesh&, const std::vector<TetId>&) { return U(rng) > 0.1; };
        const Checkpoint outer = mesh.checkpoint();
        long changed = 0;
        const int attempts = 10000;
        for (int k = 0; k < attempts; ++k) {
            // One attempt in three may worsen the mesh: many more valid ops get applied.
            ctx.require_improvement = k % 3 != 0;
            const TetId t = random_alive_tet(mesh, rng);
            OpOutcome out;
            if (k % 2 == 0) {
                const int e = static_cast<int>(U(rng) * 6);
                out = remove_edge(mesh, t, mesh.tet(t)[kEdgeVertex[e][0]], mesh.tet(t)[kEdgeVertex[e][1]], ctx);
            } else {
                out = remove_face(mesh, t, static_cast<int>(U(rng) * 4), ctx);
            }
            if (out.changed) {
                ++changed;
                for (TetId c : out.created) REQUIRE(mesh.tet_alive(c));
            }
            if (k % 100 == 99) {
                const auto rep = check_mesh(mesh);
                INFO(name << " after attempt " << k << "\n" << rep.to_string());
                REQUIRE(rep.ok());
            }
        }
        const auto rep = check_mesh(mesh);
        INFO(name << "\n" << rep.to_string());
        CHECK(rep.ok());
        CHECK(changed > 100);
        CHECK(total_volume(mesh) == Approx(vol).epsilon(1e-12));
        CHECK(same_boundary_point_set(original, mesh));
        mesh.rollback(outer);
        CHECK(mesh.bit_identical(original));
    }
}

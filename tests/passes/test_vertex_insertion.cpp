#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/optimal_cavity.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/predicates.hpp>

#include <algorithm>
#include <cmath>

using namespace remesh;

namespace {
std::vector<std::pair<double, TetId>> ranked(const TetMesh& m, const QualityOptions& q) {
    std::vector<std::pair<double, TetId>> r;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) r.emplace_back(tet_quality(m, t, q), t);
    std::sort(r.begin(), r.end());
    return r;
}
}  // namespace

TEST_CASE("optimal cavity of an interior point is star-shaped and contains the root", "[ops][insertion]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    QualityOptions q;
    auto r = ranked(m, q);
    int found = 0;
    for (int i = 0; i < 50; ++i) {
        const TetId t = r[i].second;
        const auto& v = m.tet(t);
        const Vec3 p = (m.point(v[0]) + m.point(v[1]) + m.point(v[2]) + m.point(v[3])) / 4.0;
        Cavity c;
        if (!find_optimal_cavity(m, p, {t}, {}, q, CavityOptions{}, c)) continue;
        ++found;
        CHECK(std::binary_search(c.tets.begin(), c.tets.end(), t));
        // Coning fills exactly the cavity: same volume, every new tet positive.
        double vi = 0, vj = 0;
        for (TetId x : c.tets) vi += m.volume(x);
        for (const auto& nt : c.new_tets) {
            Vec3 x[4];
            for (int k = 0; k < 4; ++k) x[k] = nt[k] == kNone ? p : m.point(nt[k]);
            REQUIRE(orient3d(x[0], x[1], x[2], x[3]) > 0);
            vj += (x[1] - x[0]).cross(x[2] - x[0]).dot(x[3] - x[0]) / 6.0;
        }
        CHECK(vj == Approx(vi).epsilon(1e-10));
        CHECK(c.worst_new > 0);
    }
    CHECK(found > 40);
}

TEST_CASE("insertion pass improves the worst tets and keeps the domain", "[ops][insertion]") {
    for (const char* name : {"rand1", "cube1k"}) {
        INFO(name);
        TetMesh m = load_mesh(test::data_path(std::string(name) + ".node"));
        const TetMesh input = m;
        const double vol = test::mesh_volume(m);
        OpStatistics stats;
        OpContext ctx;
        ctx.stats = &stats;
        auto r = ranked(m, ctx.quality);
        const double w0 = r.front().first;
        std::vector<TetId> worst;
        for (size_t i = 0; i < std::max<size_t>(1, r.size() * 35 / 1000); ++i) worst.push_back(r[i].second);
        Checkpoint outer = m.checkpoint();
        insertion_pass(m, worst, InsertionOptions{}, ctx);
        auto rep = check_mesh(m);
        INFO(rep.to_string());
        REQUIRE(rep.ok());
        CHECK(stats[OpKind::insertion].successes > 0);
        CHECK(ranked(m, ctx.quality).front().first >= w0);
        CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-12));
        m.rollback(outer);
        CHECK(m.bit_identical(input));
    }
}

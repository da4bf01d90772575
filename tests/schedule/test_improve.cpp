#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace remesh;

namespace {
// Boundary faces as sorted point triples (coordinates), for set comparison.
std::multiset<std::array<double, 9>> boundary_point_set(const TetMesh& m) {
    std::multiset<std::array<double, 9>> s;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    auto fv = m.face_vertices(t, f);
                    std::array<std::array<double, 3>, 3> p;
                    for (int i = 0; i < 3; ++i) p[i] = {m.point(fv[i]).x(), m.point(fv[i]).y(), m.point(fv[i]).z()};
                    std::sort(p.begin(), p.end());
                    s.insert({p[0][0], p[0][1], p[0][2], p[1][0], p[1][1], p[1][2], p[2][0], p[2][1], p[2][2]});
                }
    return s;
}
}  // namespace

TEST_CASE("improve_mesh never worsens the mesh and keeps it valid", "[schedule][improve]") {
    for (const char* name : {"rand1", "cube1k"}) {
        INFO(name);
        TetMesh m = load_mesh(test::data_path(std::string(name) + ".node"));
        const double vol = test::mesh_volume(m);
        ImproveOptions o;
        o.check_each_pass = true;
        ImproveResult r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        // Each pass's worst quality is at least the previous one's.
        for (size_t i = 1; i < r.passes.size(); ++i) CHECK(r.passes[i].worst_quality >= r.passes[i - 1].worst_quality);
        CHECK(r.after.min_dihedral_deg > r.before.min_dihedral_deg);
        CHECK(r.after.max_dihedral_deg < r.before.max_dihedral_deg);
        CHECK(r.after.inverted == 0);
        CHECK(check_mesh(m).ok());
        CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
        CHECK(r.status != ImproveStatus::unchanged);
        // Vertices swallowed by insertion cavities leave the mesh: every
        // output point is a corner of some tet (a simulator gives a point of
        // no tet no mass). cube1k's improvement swallows some.
        const MeshData out = m.to_data();
        std::vector<char> used(out.points.size(), 0);
        for (const auto& t : out.tets)
            for (int v : t) used[static_cast<size_t>(v)] = 1;
        CHECK(std::count(used.begin(), used.end(), 0) == 0);
    }
}

TEST_CASE("fixed boundary mode keeps the boundary triangulation exactly", "[schedule][improve]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    const auto before = boundary_point_set(m);
    ImproveOptions o;
    o.boundary.mode = BoundaryMode::fixed;
    o.operations.boundary_insertion = false;
    o.operations.boundary_edge_removal = false;
    o.operations.flip_22 = false;
    o.advanced.max_rounds = 3;
    improve_mesh(m, o);
    CHECK(boundary_point_set(m) == before);
}

TEST_CASE("every --no switch disables its operation", "[schedule][improve]") {
    TetMesh base = load_mesh(test::data_path("rand1.node"));
    auto count = [](const ImproveResult& r, const std::string& op) {
        for (const auto& c : r.operations)
            if (c.name == op) return c.attempts;
        return 0L;
    };
    struct Case {
        const char* op;
        void (*off)(ImproveOptions&);
    };
    const Case cases[] = {
        {"smoothing", [](ImproveOptions& o) { o.operations.smoothing = false; }},
        {"edge_removal", [](ImproveOptions& o) { o.operations.edge_removal = false; }},
        {"face_removal", [](ImproveOptions& o) { o.operations.face_removal = false; o.operations.multi_face_removal = false; }},
        {"multi_face_removal", [](ImproveOptions& o) { o.operations.multi_face_removal = false; }},
        {"contraction", [](ImproveOptions& o) { o.operations.contraction = false; }},
        {"insertion", [](ImproveOptions& o) { o.operations.insertion = false; }},
    };
    for (const auto& c : cases) {
        INFO(c.op);
        TetMesh m = base;
        ImproveOptions o;
        c.off(o);
        ImproveResult r = improve_mesh(m, o);
        CHECK(count(r, c.op) == 0);
    }
    TetMesh m = base;
    ImproveResult r = improve_mesh(m, ImproveOptions{});
    for (const char* op : {"smoothing", "edge_removal", "contraction", "insertion"}) CHECK(count(r, op) > 0);
}

TEST_CASE("angle goals stop the schedule early", "[schedule][improve]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    ImproveOptions o;
    o.min_angle_goal = 20;
    ImproveResult r = improve_mesh(m, o);
    CHECK(r.status == ImproveStatus::goal_met);
    CHECK(r.after.min_dihedral_deg >= 20);
    TetMesh m2 = load_mesh(test::data_path("cube1k.node"));
    ImproveResult full = improve_mesh(m2, ImproveOptions{});
    CHECK(r.passes.size() < full.passes.size());
}

TEST_CASE("goal-driven runs work on the tets that miss the goal (ImproveTuning::goal_focus)", "[schedule][improve]") {
    auto attempts = [](const ImproveResult& r) {
        long n = 0;
        for (const auto& op : r.operations) n += op.attempts;
        return n;
    };
    auto run = [](double lo, double hi, bool focus) {
        TetMesh m = load_mesh(test::data_path("cube1k.node"));
        ImproveOptions o;
        o.min_angle_goal = lo;
        o.max_angle_goal = hi;
        o.advanced.goal_focus = focus;
        ImproveResult r = improve_mesh(m, o);
        REQUIRE(check_mesh(m).ok());
        return std::make_pair(r, m);
    };
    // 15°/150°: 33 of cube1k's 1350 tets miss it. Focused: 201 attempts;
    // the whole-mesh schedule's first passes alone visit every vertex and
    // edge (4476).
    const auto [focused, fm] = run(15, 150, true);
    const auto [whole, wm] = run(15, 150, false);
    CHECK(focused.status == ImproveStatus::goal_met);
    CHECK(whole.status == ImproveStatus::goal_met);
    CHECK(focused.after.min_dihedral_deg >= 15);
    CHECK(focused.after.max_dihedral_deg <= 150);
    CHECK(5 * attempts(focused) < attempts(whole));
    // 40°/120°: 474 tets (35 %) miss it, beyond the focus's quarter: the
    // whole-mesh schedule from the start, bit for bit.
    const auto [ambitious, am] = run(40, 120, true);
    const auto [ambitious_whole, awm] = run(40, 120, false);
    CHECK(attempts(ambitious) == attempts(ambitious_whole));
    CHECK(am.bit_identical(awm));
}

TEST_CASE("goal-driven smoothing stops at the goal unless told to smooth past it", "[schedule][improve]") {
    auto run = [](bool past) {
        TetMesh m = load_mesh(test::data_path("cube1k.node"));
        ImproveOptions o;
        o.min_angle_goal = 15;
        o.max_angle_goal = 150;
        o.advanced.smooth_past_goal = past;
        const ImproveResult r = improve_mesh(m, o);
        REQUIRE(check_mesh(m).ok());
        CHECK(r.status == ImproveStatus::goal_met);
        CHECK(r.after.min_dihedral_deg >= 15);
        CHECK(r.after.max_dihedral_deg <= 150);
        return std::make_pair(r, m);
    };
    const auto [at_goal, am] = run(false);
    const auto [past_goal, pm] = run(true);
    // The two differ from the first smoothing pass on (the whole paths are
    // too chaotic to compare their quality; tests/ops/test_smoothing.cpp
    // tests the stop itself).
    CHECK_FALSE(am.bit_identical(pm));
    REQUIRE(!at_goal.passes.empty());
    REQUIRE(!past_goal.passes.empty());
    CHECK(at_goal.passes[0].thresholded_means != past_goal.passes[0].thresholded_means);
}

TEST_CASE("improvement is deterministic", "[schedule][improve]") {
    TetMesh a = load_mesh(test::data_path("rand1.node"));
    TetMesh b = load_mesh(test::data_path("rand1.node"));
    ImproveOptions o;
    o.advanced.max_rounds = 3;
    improve_mesh(a, o);
    improve_mesh(b, o);
    CHECK(a.bit_identical(b));
}

TEST_CASE("a seed renumbers the mesh: another path, the same mesh for the same seed", "[schedule][improve]") {
    const TetMesh input = load_mesh(test::data_path("rand1.node"));
    const double vol = test::mesh_volume(input);
    const auto boundary = boundary_point_set(input);
    ImproveOptions o;
    o.advanced.max_rounds = 3;
    o.boundary.mode = BoundaryMode::fixed;  // the boundary faces must survive as a point set
    o.operations.boundary_insertion = false;
    o.operations.boundary_edge_removal = false;
    o.operations.flip_22 = false;
    TetMesh plain = input;
    improve_mesh(plain, o);
    o.seed = 7;
    TetMesh a = input, b = input;
    const ImproveResult ra = improve_mesh(a, o);
    improve_mesh(b, o);
    CHECK(a.bit_identical(b));  // deterministic for a fixed seed
    const MeshData da = a.to_data(), dp = plain.to_data();
    CHECK((da.points != dp.points || da.tets != dp.tets));  // the seed takes effect
    CHECK(check_mesh(a).ok());
    CHECK(ra.after.inverted == 0);
    CHECK(ra.after.min_dihedral_deg > ra.before.min_dihedral_deg);
    CHECK(test::mesh_volume(a) == Approx(vol).epsilon(1e-10));
    CHECK(boundary_point_set(a) == boundary);
    // The renumbering alone keeps geometry, markers and vertex data.
    o.advanced.max_rounds = 0;
    o.operations.smoothing = o.operations.edge_removal = o.operations.face_removal = o.operations.contraction = o.operations.insertion = false;
    TetMesh c = input;
    const ImproveResult rc = improve_mesh(c, o);
    CHECK(rc.after.tets == rc.before.tets);
    CHECK(rc.after.min_dihedral_deg == rc.before.min_dihedral_deg);
    CHECK(boundary_point_set(c) == boundary);
    int kinds_in[4] = {0, 0, 0, 0}, kinds_out[4] = {0, 0, 0, 0};
    for (VertexId v = 0; v < input.vertex_capacity(); ++v)
        if (input.vertex_alive(v)) ++kinds_in[static_cast<int>(input.vertex_data(v).kind)];
    for (VertexId v = 0; v < c.vertex_capacity(); ++v)
        if (c.vertex_alive(v)) ++kinds_out[static_cast<int>(c.vertex_data(v).kind)];
    for (int k = 0; k < 4; ++k) CHECK(kinds_in[k] == kinds_out[k]);
    CHECK(check_mesh(c).ok());
}

TEST_CASE("impossible options are rejected", "[schedule][improve]") {
    TetMesh m = load_mesh(test::data_path("rand1.node"));
    ImproveOptions o;
    o.min_angle_goal = 80;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o = ImproveOptions{};
    o.quality.obtuse_bias = 0;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
}

TEST_CASE("on a curved domain the schedule improves without inflating the mesh", "[schedule][improve]") {
    // octopus: a curved surface whose worst tets the (fixed) surface vertices
    // pin; the desperation pass used to insert into most of the mesh and
    // tripled it (1140 -> 5221 tets) for no change of the worst angle.
    TetMesh m = load_mesh(test::data_path("octopus.node"));
    const double vol = test::mesh_volume(m);
    ImproveOptions o;
    ImproveResult r = improve_mesh(m, o);
    INFO("tets " << r.before.tets << " -> " << r.after.tets << ", " << r.after.min_dihedral_deg << "/"
                 << r.after.max_dihedral_deg);
    CHECK(r.quality_regressions == 0);
    CHECK(r.after.min_dihedral_deg > r.before.min_dihedral_deg + 5);
    CHECK(r.after.max_dihedral_deg < r.before.max_dihedral_deg - 10);
    CHECK(r.after.tets <= 3 * r.before.tets);
    CHECK(check_mesh(m).ok());
    CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
}

TEST_CASE("min_relative_gain: a round that only creeps up the means does not reset the failure count (§5.2)",
          "[schedule][improve]") {
    // knight: a curved domain of > 2000 tets (the floor's range), whose later
    // rounds raise only the means (on cube1k every successful round raises
    // the worst tet: no difference).
    TetMesh base = load_mesh(test::data_path("knight_delaunay.node"));
    auto run = [&](double rho) {
        TetMesh m = base;
        ImproveOptions o;
        o.advanced.min_relative_gain = rho;
        ImproveResult r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        CHECK(check_mesh(m).ok());
        return r;
    };
    const ImproveResult literal = run(0.0), strict = run(0.5);
    INFO("passes " << literal.passes.size() << " vs " << strict.passes.size() << "; min " << literal.after.min_dihedral_deg
                   << " vs " << strict.after.min_dihedral_deg);
    // The strict floor makes almost every means-only round a failure, so it stops sooner.
    CHECK(strict.passes.size() < literal.passes.size());
    CHECK(strict.stop_reason.find("no progress") != std::string::npos);
    CHECK(strict.after.min_dihedral_deg > strict.before.min_dihedral_deg);
    // The pass records carry the means and a non-decreasing count of attempts.
    for (size_t i = 1; i < literal.passes.size(); ++i) CHECK(literal.passes[i].attempts >= literal.passes[i - 1].attempts);
    CHECK(literal.passes.back().thresholded_means == literal.after.thresholded_means);
    TetMesh m = base;
    ImproveOptions o;
    o.advanced.min_relative_gain = 1.0;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.advanced.min_relative_gain = -0.1;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
}

TEST_CASE("the resize escape keeps a restart only if its worst tet is better, else restores the plateau exactly",
          "[schedule][improve]") {
    auto run = [](const char* name, ImproveOptions o, bool escape, ImproveResult& r) {
        TetMesh m = load_mesh(test::data_path(std::string(name) + ".node"));
        const double vol = test::mesh_volume(m);
        o.advanced.resize_escape = escape;
        r = improve_mesh(m, o);
        CHECK(r.quality_regressions == 0);
        CHECK(check_mesh(m).ok());
        CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
        return m;
    };
    SECTION("discarded: the plateau mesh comes back bit for bit") {
        ImproveOptions o;
        o.operations.insertion = false;  // cube1k stalls at ~36° without insertion; resizing does not help
        ImproveResult with, without;
        const TetMesh a = run("cube1k", o, true, with);
        const TetMesh b = run("cube1k", o, false, without);
        REQUIRE(with.resize_escape == "discarded");
        CHECK(without.resize_escape.empty());
        CHECK(a.bit_identical(b));
        CHECK(with.after.min_dihedral_deg == without.after.min_dihedral_deg);
        REQUIRE(with.passes.size() > without.passes.size());  // the escape's passes are recorded, as such
        for (size_t i = without.passes.size(); i + 1 < with.passes.size(); ++i)
            CHECK(with.passes[i].name.rfind("escape ", 0) == 0);
        CHECK(with.passes.back().name == "resize escape discarded");
    }
    SECTION("kept: the worst tet is better than at the plateau") {
        ImproveOptions o;
        o.quality.measure = Measure::volume_length;  // rand1 stalls at ~30° under vlrms3
        ImproveResult with, without;
        run("rand1", o, true, with);
        run("rand1", o, false, without);
        INFO(without.after.min_dihedral_deg << " -> " << with.after.min_dihedral_deg);
        REQUIRE(with.resize_escape == "kept");
        CHECK(with.after.worst_volume_length > without.after.worst_volume_length);
        CHECK(with.after.tets >= without.after.tets / 4);  // resizing does not throw the mesh away
    }
    SECTION("never with the user's size limits") {
        ImproveOptions o;
        o.operations.insertion = false;
        o.sizes.keep_input = true;
        ImproveResult r;
        run("cube1k", o, true, r);
        REQUIRE(r.after.min_dihedral_deg < 40);  // a plateau the escape would otherwise try
        CHECK(r.resize_escape.empty());
    }
}

// Short versions of the four scenes (a few dozen steps, small meshes): no
// inverted tet at any step, prescribed vertices exactly on their paths, and
// the qualitative behaviour of each scene. Plus: every scene file in scenes/
// loads and runs a few steps.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <elastic_sim/runner.hpp>
#include <elastic_sim/scene.hpp>

#include <string>

using namespace elastic_sim;

namespace {

std::string data_dir() { return REMESH_TEST_DATA_DIR; }

/// Runs a scene without writing files and checks the invariants of every step.
RunSummary run_checked(const Scene& scene, long steps) {
    RunOptions opt;
    opt.write_files = false;
    opt.steps = steps;
    const RunSummary s = run_scene(scene, opt);
    for (const StepStats& st : s.history) {
        CAPTURE(scene.name, st.step);
        REQUIRE(st.inverted == 0);
        REQUIRE(st.min_J > 0.0);
        REQUIRE(st.report.prescribed_error <= 1e-12);
    }
    CHECK(s.unconverged_steps == 0);
    return s;
}

Scene short_scene(const std::string& json) { return parse_scene(json, "short.json", data_dir()); }

const char* kBall = R"("mesh": {"file": "ball2k"}, "material": {"youngs_modulus": 2e5, "poisson_ratio": 0.4, "density": 1000})";

}  // namespace

TEST_CASE("short bounce: the ball falls, hits the ground and comes back up", "[sim]") {
    Scene s = short_scene(std::string("{") + kBall + R"(, "time": {"dt": 0.01, "duration": 0.5},
        "planes": [{"name": "ground", "point": [0, 0, -1.15], "normal": [0, 0, 1]}]})");
    const RunSummary r = run_checked(s, 45);
    // Upward COM velocity at some step after the impact: momentum z > 0.
    bool rebound = false;
    for (const StepStats& st : r.history) rebound |= st.momentum.z() > 0.0 && st.step > 10;
    CHECK(rebound);
    CHECK(r.min_extent.z() < 0.97 * r.initial_extent.z());  // squashed on impact
    CHECK(r.mean_newton_iterations <= 5.0);
}

TEST_CASE("short crush: compressed between two planes, springs back when the crusher vanishes", "[sim]") {
    Scene s = short_scene(std::string("{") + kBall + R"(, "damping": {"mass": 0.5}, "time": {"dt": 0.01, "duration": 0.45},
        "planes": [{"name": "ground", "point": [0, 0, -1.0], "normal": [0, 0, 1]},
                   {"name": "crusher", "normal": [0, 0, -1], "motion": [[0, [0, 0, 1.02]], [0.3, [0, 0, 0.4]]],
                    "active": [0, 0.3]}]})");
    const RunSummary r = run_checked(s, 45);
    const StepStats& at_max = r.history[30];
    CHECK(at_max.extent.z() < 0.75 * r.initial_extent.z());
    CHECK(at_max.extent.x() > r.initial_extent.x());  // bulges sideways
    CHECK(r.final_extent.z() > at_max.extent.z() + 0.1);  // springs back
}

TEST_CASE("short poke: the poked vertex follows its path exactly, then recovers", "[sim]") {
    Scene s = short_scene(std::string("{") + kBall + R"(, "gravity": [0, 0, 0], "damping": {"mass": 1.0},
        "time": {"dt": 0.01, "duration": 0.4},
        "prescribed": [{"name": "clamp", "select": {"box": {"min": [-2, -2, -2], "max": [2, 2, -0.85]}}},
                       {"name": "poke", "select": {"nearest": [0, 0, 1]},
                        "translate": [[0, [0, 0, 0]], [0.2, [0, 0, -0.3]]], "release": 0.25}]})");
    const remesh::MeshData mesh = build_scene_mesh(s);
    const SimulationOptions o = resolve_prescribed(s, mesh);
    REQUIRE(o.prescribed[1].vertices.size() == 1);
    const int v = o.prescribed[1].vertices[0];
    Simulation sim(mesh, o);
    CHECK(sim.state().mesh.vertex_data(v).fixed);  // the remesher sees prescribed vertices as fixed
    const double z0 = sim.state().position(v).z();
    double z_release = 0.0;
    for (int k = 0; k < 40; ++k) {
        const StepReport rep = sim.step();
        CAPTURE(k);
        REQUIRE(sim.min_J() > 0.0);
        REQUIRE(measure(sim).inverted == 0);
        const double t = sim.state().time;
        if (t <= 0.25 + 1e-12) {
            const double expected = z0 - 0.3 * std::min(1.0, t / 0.2);
            REQUIRE(std::abs(sim.state().position(v).z() - expected) <= 1e-12);
            REQUIRE(rep.prescribed_error <= 1e-12);
            z_release = sim.state().position(v).z();
        }
    }
    CHECK(sim.state().position(v).z() > z_release + 0.05);  // moved back out
    CHECK(!sim.state().mesh.vertex_data(v).fixed);
}

TEST_CASE("short twist: clamped ends follow the rotation exactly, no tet inverts", "[sim]") {
    Scene s = short_scene(R"({"mesh": {"generate": "bar", "size": [3, 1, 1], "cells": [12, 4, 4]},
        "material": {"youngs_modulus": 1e5, "poisson_ratio": 0.4}, "gravity": [0, 0, 0], "damping": {"mass": 1.0},
        "time": {"dt": 0.01, "duration": 0.4},
        "prescribed": [
          {"name": "left", "select": {"box": {"min": [-1, -1, -1], "max": [0.001, 2, 2]}},
           "rotate": {"center": [0, 0.5, 0.5], "axis": [1, 0, 0], "angle_deg": [[0, 0], [0.3, -60]]}, "release": 0.3},
          {"name": "right", "select": {"box": {"min": [2.999, -1, -1], "max": [4, 2, 2]}},
           "rotate": {"center": [3, 0.5, 0.5], "axis": [1, 0, 0], "angle_deg": [[0, 0], [0.3, 60]]}, "release": 0.3}]})");
    const RunSummary r = run_checked(s, 40);
    CHECK(r.history[30].energy.elastic > 1.0);  // twisted
    CHECK(r.max_prescribed_error <= 1e-12);
}

TEST_CASE("every scene file loads and runs a few steps", "[sim]") {
    for (const char* name : {"bounce", "bounce_hard", "crush", "poke", "twist"}) {
        const Scene s = load_scene(std::string(ELASTIC_SIM_SCENE_DIR) + "/" + name + ".json");
        CAPTURE(name);
        CHECK(s.name == name);
        run_checked(s, 3);
    }
}

namespace {

/// Every step after the first repair holds the angle bounds and has no inverted tet.
void require_bounds(const RunSummary& r, double lo, double hi) {
    for (const StepStats& st : r.history) {
        if (st.step == 0) continue;  // the input mesh, before any repair
        CAPTURE(st.step);
        REQUIRE(st.min_dihedral >= lo - 1e-9);
        REQUIRE(st.max_dihedral <= hi + 1e-9);
    }
}

}  // namespace

TEST_CASE("short crush with dynamic remeshing: bounds held at every step, state carried", "[sim][dynamic]") {
    Scene s = short_scene(std::string("{") + kBall + R"(, "damping": {"mass": 0.5}, "time": {"dt": 0.01, "duration": 0.45},
        "planes": [{"name": "ground", "point": [0, 0, -1.0], "normal": [0, 0, 1]},
                   {"name": "crusher", "normal": [0, 0, -1], "motion": [[0, [0, 0, 1.02]], [0.3, [0, 0, -0.3]]],
                    "active": [0, 0.3]}],
        "remesh": {"mode": "dynamic", "min_dihedral": 10, "max_dihedral": 170}})");
    const RunSummary r = run_checked(s, 45);
    require_bounds(r, 10, 170);
    CHECK(r.remeshed_volume_cumulative > 0.0);  // the crush really needed repairs
    CHECK(r.final_extent.z() > r.history[30].extent.z() + 0.1);  // springs back
}

TEST_CASE("short twist with dynamic remeshing: clamped ends exact, bounds held", "[sim][dynamic]") {
    Scene s = short_scene(R"({"mesh": {"generate": "bar", "size": [3, 1, 1], "cells": [12, 4, 4]},
        "material": {"youngs_modulus": 1e5, "poisson_ratio": 0.4}, "gravity": [0, 0, 0], "damping": {"mass": 1.0},
        "time": {"dt": 0.01, "duration": 0.4},
        "prescribed": [
          {"name": "left", "select": {"box": {"min": [-1, -1, -1], "max": [0.001, 2, 2]}},
           "rotate": {"center": [0, 0.5, 0.5], "axis": [1, 0, 0], "angle_deg": [[0, 0], [0.3, -120]]}, "release": 0.3},
          {"name": "right", "select": {"box": {"min": [2.999, -1, -1], "max": [4, 2, 2]}},
           "rotate": {"center": [3, 0.5, 0.5], "axis": [1, 0, 0], "angle_deg": [[0, 0], [0.3, 120]]}, "release": 0.3}],
        "remesh": {"mode": "dynamic", "min_dihedral": 15, "max_dihedral": 165}})");
    const RunSummary r = run_checked(s, 40);
    require_bounds(r, 15, 165);
    CHECK(r.max_prescribed_error <= 1e-12);
}

TEST_CASE("short hard bounce with dynamic remeshing: bounds held through the impact, the ball comes back up", "[sim][dynamic]") {
    // A soft ball hits the ground at about 7.7 m/s (as in scenes/bounce.json;
    // stronger gravity keeps the fall short) and flattens: without
    // remeshing the tets leave 10-170°.
    const std::string scene = R"({"mesh": {"file": "ball2k"},
        "material": {"youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}, "gravity": [0, 0, -30],
        "time": {"dt": 0.01, "duration": 0.6},
        "planes": [{"name": "ground", "point": [0, 0, -2.0], "normal": [0, 0, 1]}],
        "remesh": {"mode": "MODE", "boundary_insertion": false}})";
    auto with_mode = [&](const std::string& mode) {
        std::string j = scene;
        j.replace(j.find("MODE"), 4, mode);
        return short_scene(j);
    };
    const long steps = 60;
    const RunSummary none = run_checked(with_mode("none"), steps);
    CHECK(none.min_dihedral < 10.0);  // the impact really breaks the bounds
    const RunSummary r = run_checked(with_mode("dynamic"), steps);
    require_bounds(r, 10, 170);
    CHECK(r.remeshed_volume_cumulative > 0.0);
    CHECK(r.min_extent.z() < 0.7 * r.initial_extent.z());  // flattened
    bool rebound = false;
    for (const StepStats& st : r.history) rebound |= st.momentum.z() > 0.0 && st.step > 30;
    CHECK(rebound);
    CHECK(r.max_newton_iterations <= 40);  // no stall after remeshing
}

TEST_CASE("the twist scene with boundary insertion keeps a valid mesh through the release", "[sim][dynamic][long]") {
    // scenes/twist.json (2.5 turns, released at step 500) with the mesher's
    // boundary insertion on. At step 544 a boundary insertion's cavity
    // touched itself at one vertex: every face was matched, but that
    // vertex's tets formed two fans, and the simulation refused to read the
    // mesh ("non-manifold vertex"). Insertion now rejects such a cavity.
    Scene s = load_scene(std::string(ELASTIC_SIM_SCENE_DIR) + "/twist.json");
    s.remesh.boundary_insertion = true;
    RunOptions opt;
    opt.write_files = false;
    opt.steps = 560;
    const RunSummary r = run_scene(s, opt);
    REQUIRE(static_cast<long>(r.history.size()) >= 560);
    for (const StepStats& st : r.history) {
        CAPTURE(st.step);
        REQUIRE(st.inverted == 0);
    }
    require_bounds(r, 10, 170);
}

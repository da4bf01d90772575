// Scene-file error cases (the message names the key and the problem) and the
// elastic-sim command: exit codes and the files a run writes.
#include <catch2/catch.hpp>

#include <elastic_sim/runner.hpp>
#include <elastic_sim/scene.hpp>

#include <remesh/mesh_io.hpp>
#include <remesh/tet_mesh.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

using namespace elastic_sim;
namespace fs = std::filesystem;

namespace {

const std::string kValid = R"({"mesh": {"generate": "ball", "radius": 1, "cells": 2}, "time": {"dt": 0.01, "duration": 0.05}})";

/// The SceneError message of parsing text (empty if it parses).
std::string error_of(const std::string& text) {
    try {
        parse_scene(text, "bad.json", REMESH_TEST_DATA_DIR);
    } catch (const SceneError& e) {
        return e.what();
    }
    return {};
}

/// kValid with one top-level member added or replaced.
std::string with(const std::string& member) {
    return std::string(R"({"mesh": {"generate": "ball", "radius": 1, "cells": 2}, "time": {"dt": 0.01, "duration": 0.05}, )") +
           member + "}";
}

class TempDir {
public:
    TempDir() {
        std::random_device rd;
        do m_path = fs::temp_directory_path() / ("elastic_sim_test_" + std::to_string(rd()));
        while (!fs::create_directory(m_path));
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    fs::path path() const { return m_path; }

private:
    fs::path m_path;
};

int run_cli(const std::string& args) {
    const int status = std::system((std::string(ELASTIC_SIM_CLI) + " " + args + " > /dev/null 2>&1").c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST_CASE("scene file errors name the key and the problem", "[sim]") {
    CHECK(error_of(kValid).empty());
    CHECK_THAT(error_of("{ \"mesh\": "), Catch::Contains("bad.json: invalid JSON"));
    CHECK_THAT(error_of("[1, 2]"), Catch::Contains("expected an object, got an array"));
    CHECK_THAT(error_of(R"({"time": {"dt": 0.01, "duration": 1}})"), Catch::Contains("missing key \"mesh\""));
    CHECK_THAT(error_of(R"({"mesh": {"generate": "ball"}})"), Catch::Contains("missing key \"time\""));
    CHECK_THAT(error_of(R"({"mesh": {"generate": "ball"}, "time": {"dt": 0.01, "duraton": 1}})"),
               Catch::Contains("bad.json: time.duraton: unknown key (expected one of: dt, duration)"));
    CHECK_THAT(error_of(R"({"mesh": {"generate": "ball"}, "time": {"dt": "fast", "duration": 1}})"),
               Catch::Contains("time.dt: expected a number, got a string"));
    CHECK_THAT(error_of(R"({"mesh": {"generate": "ball"}, "time": {"dt": -0.01, "duration": 1}})"),
               Catch::Contains("time.dt: must be > 0, got -0.01"));
    CHECK_THAT(error_of(with(R"("material": {"poisson_ratio": 0.5})")), Catch::Contains("material.poisson_ratio: must be in [0, 0.5)"));
    CHECK_THAT(error_of(with(R"("material": {"model": "rubber"})")),
               Catch::Contains("material.model: 'rubber' is not one of: stable_neo_hookean, corotational"));
    CHECK_THAT(error_of(with(R"("gravity": [0, -9.81])")), Catch::Contains("gravity: expected an array of 3 numbers, got an array of 2"));
    CHECK_THAT(error_of(with(R"("planes": [{"point": [0, 0, 0], "normal": [0, 0, 0]}])")),
               Catch::Contains("planes[0].normal: must be a nonzero vector"));
    CHECK_THAT(error_of(with(R"("planes": [{"normal": [0, 0, 1]}])")), Catch::Contains("planes[0]: missing key \"point\""));
    // A fallback mesh is a generated one: its kind is required (a fuzz finding:
    // json::at's own exception escaped).
    CHECK_THAT(error_of(R"({"mesh": {"file": "no-such-mesh", "fallback": {"radius": 1}}, "time": {"dt": 0.01, "duration": 1}})"),
               Catch::Contains("mesh.fallback: missing key \"generate\""));
    CHECK_THAT(error_of(with(R"("planes": [{"normal": [0, 0, 1], "motion": [[0, [0, 0, 1]], [0, [0, 0, 2]]]}])")),
               Catch::Contains("planes[0].motion[1][0]: keyframe times must increase strictly"));
    CHECK_THAT(error_of(with(R"("planes": [{"normal": [0, 0, 1], "point": [0, 0, 0], "active": [1, 0.5]}])")),
               Catch::Contains("planes[0].active: until must be after from"));
    CHECK_THAT(error_of(with(R"("prescribed": [{"select": {"box": {"min": [0, 0, 0]}}}])")),
               Catch::Contains("prescribed[0].select.box: needs min and max"));
    CHECK_THAT(error_of(with(R"("prescribed": [{"select": {"ids": [1], "nearest": [0, 0, 0]}}])")),
               Catch::Contains("prescribed[0].select: give exactly one of ids, box, nearest"));
    CHECK_THAT(error_of(with(R"("prescribed": [{"select": {"ids": [1]}, "rotate": {"axis": [1, 0, 0], "angle_deg": [[0, 0]]}}])")),
               Catch::Contains("prescribed[0].rotate: missing key \"center\""));
    CHECK_THAT(error_of(with(R"("remesh": {"mode": "sometimes"})")),
               Catch::Contains("remesh.mode: 'sometimes' is not one of: none, static, dynamic"));
    CHECK_THAT(error_of(with(R"("remesh": {"min_dihedral": 80})")), Catch::Contains("remesh: min_dihedral must be in [0, 70.5) degrees"));
    CHECK_THAT(error_of(with(R"("remesh": {"boundary": "free"})")),
               Catch::Contains("remesh.boundary: 'free' is not one of: quadric, constrained, fixed"));
    CHECK_THAT(error_of(with(R"("remesh": {"transfer": "strain"})")),
               Catch::Contains("remesh.transfer: 'strain' is not one of: rest_positions, rest_metric"));
    CHECK_THAT(error_of(with(R"("remesh": {"boundary_insertion": 1})")), Catch::Contains("remesh.boundary_insertion: "));
    CHECK_THAT(error_of(with(R"("remesh": {"smoothing": "no"})")), Catch::Contains("remesh.smoothing: "));
    CHECK_THAT(error_of(with(R"("remesh": {"transfr": "rest_metric"})")), Catch::Contains("transfr"));
    {
        const Scene sc = parse_scene(std::string("{") + R"("mesh": {"generate": "ball"}, "time": {"dt": 0.01, "duration": 1},
            "remesh": {"transfer": "rest_metric", "boundary": "fixed", "smoothing": false, "boundary_insertion": false}})",
                                     "x.json", REMESH_TEST_DATA_DIR);
        CHECK(sc.options.rest_transfer == RestTransfer::rest_metric);
        CHECK(sc.remesh.boundary == "fixed");
        CHECK(!sc.remesh.smoothing);
        CHECK(!sc.remesh.boundary_insertion);
    }
    CHECK_THAT(error_of(with(R"("output": {"every": 0})")), Catch::Contains("output.every: must be in [1, "));
    CHECK_THAT(error_of(R"({"mesh": {"file": "no_such_mesh"}, "time": {"dt": 0.01, "duration": 1}})"),
               Catch::Contains("mesh.file: mesh file 'no_such_mesh' not found"));
    CHECK_THAT(error_of(R"({"mesh": {"generate": "ball", "size": [1, 1, 1]}, "time": {"dt": 0.01, "duration": 1}})"),
               Catch::Contains("mesh.size: not a parameter of a generated ball"));
    // A missing file with a fallback uses the generated mesh.
    const Scene fb = parse_scene(R"({"mesh": {"file": "no_such_mesh", "fallback": {"generate": "bar"}}, "time": {"dt": 0.01, "duration": 1}})",
                                 "x.json", REMESH_TEST_DATA_DIR);
    CHECK(fb.mesh.file.empty());
    REQUIRE(fb.mesh.generate);
    CHECK(fb.mesh.generate->kind == "bar");
}

TEST_CASE("selection and remesh-mode errors are reported against the scene", "[sim]") {
    const Scene empty_box = parse_scene(with(R"("prescribed": [{"select": {"box": {"min": [5, 5, 5], "max": [6, 6, 6]}}}])"), "s.json", ".");
    const remesh::MeshData mesh = build_scene_mesh(empty_box);
    try {
        resolve_prescribed(empty_box, mesh);
        FAIL("no error");
    } catch (const SceneError& e) {
        CHECK(e.key() == "prescribed[0].select.box");
        CHECK_THAT(e.what(), Catch::Contains("selects no vertex"));
    }
    const Scene bad_id = parse_scene(with(R"("prescribed": [{"select": {"ids": [100000]}}])"), "s.json", ".");
    CHECK_THROWS_WITH(resolve_prescribed(bad_id, mesh), Catch::Contains("prescribed[0].select.ids: vertex 100000 out of range"));
    CHECK_THROWS_WITH(make_remesh_hook(bad_id, "adaptive"), Catch::Contains("remesh.mode: 'adaptive' is not one of"));
    CHECK(make_remesh_hook(bad_id, "dynamic") != nullptr);
    CHECK(make_remesh_hook(bad_id, "static") != nullptr);
    CHECK(make_remesh_hook(bad_id, "none") != nullptr);
}

TEST_CASE("generated meshes are valid and positively oriented", "[sim]") {
    for (const remesh::MeshData& d : {generate_ball(1.0, 3), generate_bar(Vec3(3, 1, 1), {{6, 2, 2}})}) {
        REQUIRE_NOTHROW(remesh::TetMesh::from_data(d));
        for (const auto& t : d.tets)
            CHECK(edge_matrix(d.points[t[0]], d.points[t[1]], d.points[t[2]], d.points[t[3]]).determinant() > 0.0);
    }
}

TEST_CASE("elastic-sim: exit codes and output files", "[sim]") {
    TempDir dir;
    const fs::path scene = dir.path() / "tiny.json";
    std::ofstream(scene) << R"({"name": "tiny", "mesh": {"generate": "ball", "radius": 1, "cells": 2},
        "time": {"dt": 0.01, "duration": 1.0}, "planes": [{"point": [0, 0, -1.05], "normal": [0, 0, 1]}]})";
    const fs::path out = dir.path() / "out";
    CHECK(run_cli("run " + scene.string() + " -o " + out.string() + " --steps 4 --quiet") == 0);
    CHECK(fs::exists(out / "tiny.pvd"));
    CHECK(fs::exists(out / "frames" / "step_00004.vtu"));
    CHECK(!fs::exists(out / "frames" / "step_00005.vtu"));  // --steps overrides the duration
    CHECK(fs::exists(out / "summary.json"));
    std::ifstream csv(out / "steps.csv");
    std::string header;
    std::getline(csv, header);
    CHECK(header ==
          "step,time,min_dihedral,max_dihedral,inverted,tets,remeshed_volume_step,remeshed_volume_cumulative,energy,"
          "newton_iterations,sim_seconds,remesh_seconds");
    int rows = 0;
    for (std::string line; std::getline(csv, line);) ++rows;
    CHECK(rows == 5);
    // Frames read back with the library's reader, with the simulation arrays.
    const remesh::MeshData frame = remesh::read_mesh((out / "frames" / "step_00004.vtu").string());
    CHECK(frame.tets.size() == generate_ball(1.0, 2).tets.size());

    const fs::path bad = dir.path() / "bad.json";
    std::ofstream(bad) << R"({"mesh": {"generate": "ball"}, "time": {"dt": 0.01, "duraton": 1}})";
    CHECK(run_cli("run " + bad.string() + " -o " + (dir.path() / "bad_out").string()) == 2);
    CHECK(!fs::exists(dir.path() / "bad_out"));
    CHECK(run_cli("run " + scene.string() + " -o " + (dir.path() / "o2").string() + " --remesh dynamic --quiet") == 0);
    CHECK(fs::exists(dir.path() / "o2" / "steps.csv"));
    CHECK(run_cli("run " + (dir.path() / "missing.json").string() + " -o x") == 2);
    CHECK(run_cli("run " + scene.string()) == 2);  // -o is required
    CHECK(run_cli("run " + scene.string() + " -o y --remesh sometimes") == 2);
}

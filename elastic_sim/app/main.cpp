// elastic-sim: runs an elastic_sim scene and writes its frames and logs.
//   elastic-sim run SCENE.json -o OUTDIR [--remesh dynamic|static|none] [--steps N] [--quiet]
// Exit codes: 0 success, 1 runtime failure (I/O, simulation), 2 bad command
// line or scene file.
#include <elastic_sim/runner.hpp>
#include <elastic_sim/scene.hpp>

#include <remesh/error.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

namespace {

void print_progress(const elastic_sim::StepStats& s, long total) {
    std::printf("step %6ld/%ld  t=%8.4f  newton=%2d  dihedral=[%6.2f, %6.2f]  inverted=%ld  E=%.6g  %.3fs%s\n", s.step, total,
                s.time, s.report.newton_iterations, s.min_dihedral, s.max_dihedral, s.inverted, s.energy.total(),
                s.report.seconds, s.step > 0 && !s.report.converged ? "  (not converged)" : "");
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"elastic-sim: Lagrangian elastic FEM scenes (backward Euler, projected Newton)"};
    app.require_subcommand(1);
    CLI::App* run = app.add_subcommand("run", "run a scene file");
    std::string scene_file, out_dir, remesh;
    long steps = -1;
    bool quiet = false;
    run->add_option("scene", scene_file, "scene JSON file")->required();
    run->add_option("-o,--output", out_dir, "output directory")->required();
    run->add_option("--remesh", remesh, "remeshing mode (overrides the scene)")->check(CLI::IsMember({"dynamic", "static", "none"}));
    run->add_option("--steps", steps, "number of steps (overrides the scene's duration)")->check(CLI::PositiveNumber);
    run->add_flag("--quiet", quiet, "no per-step progress");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        const elastic_sim::Scene scene = elastic_sim::load_scene(scene_file);
        elastic_sim::RunOptions opt;
        opt.out_dir = out_dir;
        if (steps > 0) opt.steps = steps;
        if (!remesh.empty()) opt.remesh = remesh;
        if (!quiet) opt.progress = print_progress;
        // Fail on an unavailable remeshing mode before anything is written.
        elastic_sim::make_remesh_hook(scene, opt.remesh.value_or(scene.remesh.mode));
        const elastic_sim::RunSummary s = elastic_sim::run_scene(scene, opt);
        std::printf("%s: %ld steps, %ld tets, %.2f steps/s (physics), %.2f Newton iterations/step, dihedral [%.2f, %.2f], "
                    "max inverted %ld, %ld unconverged; wrote %s\n",
                    s.scene.c_str(), s.steps, s.tets, s.steps_per_second, s.mean_newton_iterations, s.min_dihedral,
                    s.max_dihedral, s.max_inverted, s.unconverged_steps, out_dir.c_str());
        return 0;
    } catch (const elastic_sim::SceneError& e) {
        std::cerr << "elastic-sim: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "elastic-sim: " << e.what() << '\n';
        return 1;
    }
}

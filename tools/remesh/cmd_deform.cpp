// remesh deform IN -o OUTDIR --motion ...: scripted deformation with dynamic
// improvement at every step (reference §9.1-9.3), written as a VTU series.
#include "cli.hpp"
#include "interrupt.hpp"
#include "motion.hpp"

#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/quality.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <unistd.h>

namespace remesh::cli {

namespace {

namespace fs = std::filesystem;

struct DeformArgs {
    std::string input, output, motion = "twist", schedule = "dynamic", boundary = "quadric", axis = "auto";
    std::string prepare = "static", passes = "auto";
    double prepare_time = 120;
    int steps = 90, every = 1, max_substeps = DynamicOptions{}.max_substeps;
    bool back = false, quiet = false, verbose = false, no_vtu = false, check = false, keep_fixed_tets = false;
    int threads = 0;
    double min_angle = 10, max_angle = 170, min_volume_length = DynamicOptions{}.advanced.min_volume_length;
    double angle = 360, fixed_fraction = 0.25, pinch_depth = 0.5, stretch_factor = 5, bow_amplitude = 0.25;
    double hausdorff = 1e-3, feature_angle = 45.0;
    bool hausdorff_abs = false;
};

int parse_axis(const std::string& s) {
    if (s == "auto") return -1;
    if (s == "x") return 0;
    if (s == "y") return 1;
    if (s == "z") return 2;
    throw OptionError("--axis must be x, y, z or auto, got '" + s + "'");
}

/// Per-tet cell data of a frame: dihedral extremes, quality, remeshed flag.
std::vector<NamedArray> cell_arrays(const MeshData& m, const std::vector<std::uint8_t>& changed) {
    NamedArray mn{"min_dihedral", 1, {}}, mx{"max_dihedral", 1, {}}, q{"quality_minsine", 1, {}},
        rem{"remeshed", 1, {}};
    QualityOptions qo{Measure::min_sine, 0.7};
    for (size_t t = 0; t < m.tets.size(); ++t) {
        const auto& v = m.tets[t];
        const auto a = dihedral_angles(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
        const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
        mn.values.push_back(*lo * 180.0 / M_PI);
        mx.values.push_back(*hi * 180.0 / M_PI);
        q.values.push_back(tet_quality(qo, m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]));
        rem.values.push_back(t < changed.size() ? changed[t] : 0);
    }
    return {mn, mx, q, rem};
}

std::string frame_name(long step) {
    std::ostringstream o;
    o << "step_" << std::setw(4) << std::setfill('0') << step << ".vtu";
    return o.str();
}

void write_pvd(const fs::path& path, const std::vector<std::pair<long, std::string>>& frames) {
    const fs::path tmp = path.string() + ".tmp";
    {
        std::ofstream o(tmp);
        if (!o) throw IoError(path.string(), 0, "cannot write the collection file");
        o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
        for (const auto& [step, name] : frames)
            o << "    <DataSet timestep=\"" << step << "\" part=\"0\" file=\"" << name << "\"/>\n";
        o << "  </Collection>\n</VTKFile>\n";
        if (!o) throw IoError(path.string(), 0, "write failed");
    }
    fs::rename(tmp, path);
}

int run_deform(const DeformArgs& a) {
    if (a.steps < 1) throw OptionError("--steps must be >= 1");
    if (a.every < 1) throw OptionError("--every must be >= 1");
    MotionParameters mp;
    mp.kind = parse_motion(a.motion);
    mp.axis = parse_axis(a.axis);
    mp.twist_degrees = a.angle;
    mp.fixed_fraction = mp.kind == MotionKind::twist ? a.fixed_fraction : 0.0;
    mp.pinch_depth = a.pinch_depth;
    mp.stretch_factor = a.stretch_factor;
    mp.bow_amplitude = a.bow_amplitude;
    DynamicOptions opt;
    check_angle_flags(a.min_angle, a.max_angle);
    opt.min_dihedral = a.min_angle;
    opt.max_dihedral = a.max_angle;
    opt.schedule = with_flag("--schedule", [&] { return parse_dynamic_schedule(a.schedule); });
    opt.boundary.mode = with_flag("--boundary", [&] { return parse_boundary_mode(a.boundary); });
    opt.boundary.hausdorff = a.hausdorff;
    opt.boundary.hausdorff_absolute = a.hausdorff_abs;
    opt.boundary.feature_angle = a.feature_angle;
    opt.check_each_step = a.check;
    opt.keep_fixed_tets = a.keep_fixed_tets;
    opt.parallel.threads = a.threads;
    opt.parallel.scheduling = pass_scheduling(a.passes);
    opt.max_substeps = a.max_substeps;
    opt.advanced.min_volume_length = a.min_volume_length;

    validate_dynamic_options(opt);
    if (a.prepare != "static" && a.prepare != "none")
        throw OptionError("--prepare must be static or none, got '" + a.prepare + "'");
    MeshData input = read_mesh(a.input);
    if (a.prepare == "static") {
        // Start from a well-shaped mesh, as the reference's experiments do
        // (§9.1): slivers of a Delaunay input inside a fixed region could
        // never be repaired once their vertices are fixed.
        TetMesh m = TetMesh::from_data(input, nullptr, a.threads);
        ImproveOptions io;
        io.time_limit = a.prepare_time;
        io.parallel.threads = a.threads;
        io.parallel.scheduling = opt.parallel.scheduling;
        const ImproveResult ir = improve_mesh(m, io, {}, [](auto&&...) { return interrupt_signal() == 0; });
        check_interrupted("no output written");
        if (!a.quiet)
            std::cout << std::fixed << std::setprecision(2) << "prepared the input with the static schedule: dihedral "
                      << ir.before.min_dihedral_deg << "-" << ir.before.max_dihedral_deg << " -> "
                      << ir.after.min_dihedral_deg << "-" << ir.after.max_dihedral_deg << " deg, " << ir.after.tets
                      << " tets, " << ir.seconds << " s\n";
        input = m.to_data();
    } else if (a.prepare != "none") {
        throw OptionError("--prepare must be static or none, got '" + a.prepare + "'");
    }
    // The mesher's warnings (a step stopped at the work cap, a repair
    // abandoned around inverted tets) go to stderr unless --quiet; --verbose
    // adds its per-step summary of every repairing step.
    const Logger logger = a.quiet ? Logger{}
                                  : Logger([](LogLevel level, const std::string& m) {
                                        // (On a terminal, first off the progress line.)
                                        std::cerr << (isatty(2) ? "\r\033[K" : "")
                                                  << (level >= LogLevel::warning ? "warning: " : "") << m << "\n";
                                    },
                                    a.verbose ? LogLevel::info : LogLevel::warning);
    DynamicMesher mesher(input, opt, logger);  // validates mesh and options before anything is written
    if (a.prepare == "static") {
        // The static schedule keeps the boundary exact; the steps' boundary
        // mode and bounds may reach further at rest. Repair now, while every
        // vertex is free: once the clamp fixes its vertices, a bad tet among
        // them could never change. A fresh mesher then starts the steps, so
        // the remeshed volume counts the motion's repairs only.
        const StepResult at_rest = mesher.improve();
        if (at_rest.status != StepStatus::unchanged) {
            mesher = DynamicMesher(mesher.mesh(), opt, logger);
            if (!a.quiet)
                std::cout << std::fixed << std::setprecision(2) << "repaired at rest to the bounds: dihedral "
                          << at_rest.stats.min_dihedral << "-" << at_rest.stats.max_dihedral << " deg, "
                          << at_rest.stats.tets << " tets (" << step_status_name(at_rest.status) << ")\n";
        }
    }
    std::vector<Vec3> rest = mesher.mesh().points;
    const Motion motion(mp, rest);

    const fs::path out(a.output);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw IoError(a.output, 0, "cannot create the output directory: " + ec.message());
    std::ofstream csv(out / "steps.csv");
    if (!csv) throw IoError((out / "steps.csv").string(), 0, "cannot create the file");
    csv << "step,min_dihedral,max_dihedral,inverted,tets,remeshed_volume_step,remeshed_volume_cumulative,seconds,"
           "substeps,repair_work\n"
        << std::setprecision(10);

    const bool tty = isatty(2) && !a.quiet;
    std::vector<std::pair<long, std::string>> frames;
    auto write_frame = [&](long step, const StepResult* r) {
        if (a.no_vtu) return;
        const MeshData& m = r ? r->mesh : mesher.mesh();
        const std::vector<std::uint8_t> none;
        NamedArray disp{"displacement", 3, {}};
        for (size_t i = 0; i < m.points.size(); ++i)
            for (int k = 0; k < 3; ++k) disp.values.push_back(m.points[i][k] - rest[i][k]);
        const std::string name = frame_name(step);
        write_vtu((out / name).string(), m, cell_arrays(m, r ? r->changed_tets : none), {disp});
        frames.emplace_back(step, name);
    };
    write_frame(0, nullptr);

    const long total = a.back ? 2L * a.steps : a.steps;
    double worst_min = 180, worst_max = 0, seconds = 0;
    long failed = 0, inverted_steps = 0, substeps = 0, first_inverted = 0, most_inverted = 0;
    double worst_surface_ratio = 0;  // hausdorff mode: measured distance / bound, worst repair
    long relaxed_steps = 0, relaxed_tets = 0;  // hausdorff mode: StepStats::bound_relaxed_tets
    StepResult last;
    // The clamped vertices are the input's vertices in the clamped region,
    // fixed once: the mesher carries the flags through its steps, and the
    // vertices it creates later stay free. (Re-deriving the flags from
    // transferred rest positions would freeze new vertices near the clamp,
    // whose rest positions are interpolated, while the motion still moves
    // them: tets of four such vertices could neither follow nor be repaired.)
    {
        std::vector<std::uint8_t> fixed(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) fixed[i] = motion.fixed(rest[i]) ? 1 : 0;
        mesher.set_fixed(fixed);
    }
    for (long k = 1; k <= total; ++k) {
        check_interrupted("kept the frames and steps.csv rows of the finished steps, no deform.pvd");
        const double s = k <= a.steps ? double(k) / a.steps : double(2 * a.steps - k) / a.steps;
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) pos[i] = motion.position(rest[i], s);
        StepResult r = mesher.step(pos);
        if (!r.transfer.identity) {
            // A vertex the repair created or moved is the material point now
            // at its position: its rest position is the motion's exact
            // inverse there. (Interpolating rest positions over the old tets
            // is exact only for a motion affine on every tet; a strong twist
            // is far from that at the scale of a tet, and the error, mapped
            // forward by the deformation gradient, sends new vertices'
            // targets several edge lengths astray.)
            rest.resize(r.mesh.points.size());
            for (size_t i = 0; i < rest.size(); ++i) rest[i] = motion.rest_position(r.mesh.points[i], s);
        }
        const StepStats& st = r.stats;
        worst_min = std::min(worst_min, st.min_dihedral);
        worst_max = std::max(worst_max, st.max_dihedral);
        seconds += st.seconds;
        if (r.status == StepStatus::bounds_not_met) ++failed;
        substeps += st.substeps;
        if (st.surface.active && st.surface.bound > 0)
            worst_surface_ratio = std::max(worst_surface_ratio, st.surface.hausdorff() / st.surface.bound);
        if (st.bound_relaxed_tets > 0) ++relaxed_steps, relaxed_tets += st.bound_relaxed_tets;
        if (st.inverted_after > 0) {
            ++inverted_steps;
            if (!first_inverted) first_inverted = k;
            most_inverted = std::max(most_inverted, st.inverted_after);
        }
        csv << k << ',' << st.min_dihedral << ',' << st.max_dihedral << ',' << st.inverted_after << ',' << st.tets
            << ',' << st.remeshed_volume << ',' << st.cumulative_remeshed_volume << ',' << st.seconds << ','
            << st.substeps << ',' << st.repair_work << std::endl;
        if (k % a.every == 0 || k == total) write_frame(k, &r);
        if (tty)
            std::cerr << "\rstep " << k << "/" << total << std::fixed << std::setprecision(2) << "  dihedral "
                      << st.min_dihedral << "-" << st.max_dihedral << "  tets " << st.tets << "  remeshed "
                      << 100.0 * st.cumulative_remeshed_volume << "%   " << std::flush;
        last = std::move(r);
    }
    if (tty) std::cerr << "\n";
    csv.close();
    if (!csv) throw IoError((out / "steps.csv").string(), 0, "write failed");
    if (!a.no_vtu) write_pvd(out / "deform.pvd", frames);
    if (!a.quiet) {
        std::cout << std::fixed << std::setprecision(2) << "deform " << a.motion << " (" << a.schedule << "): "
                  << total << " steps, dihedral range over all steps " << worst_min << "-" << worst_max
                  << " deg, cumulative remeshed volume " << 100.0 * mesher.cumulative_remeshed_volume() << "% ("
                  << 100.0 * mesher.cumulative_remeshed_volume(false) << "% excluding smoothing), "
                  << (failed ? std::to_string(failed) + " steps out of bounds, " : "") << inverted_steps
                  << " steps with inverted tets, " << substeps << " sub-steps, " << last.stats.tets << " tets, "
                  << seconds << " s remeshing\n";
        if (opt.boundary.mode == BoundaryMode::hausdorff)
            std::cout << "surface: worst measured two-sided distance of a repair " << std::setprecision(3)
                      << worst_surface_ratio << " x its bound"
                      << (relaxed_steps ? "; bound relaxed in " + std::to_string(relaxed_steps) + " steps for " +
                                              std::to_string(relaxed_tets) + " tets it left out of the quality bounds"
                                        : std::string())
                      << "\n";
        std::cout << "wrote " << (out / "steps.csv").string();
        if (!a.no_vtu) std::cout << " and " << (out / "deform.pvd").string() << " (" << frames.size() << " frames)";
        std::cout << "\n";
    }
    if (inverted_steps > 0) {
        // Everything is written (the frames show where); the run still failed.
        std::cerr << "remesh deform: error: " << inverted_steps << " step" << (inverted_steps > 1 ? "s" : "")
                  << " ended with inverted tets (first: step " << first_inverted << ", at most " << most_inverted
                  << " inverted tets in a step); raise --max-substeps or use smaller steps\n";
        return kInvertedResult;
    }
    return kOk;
}

}  // namespace

Command register_deform(CLI::App& app) {
    auto a = std::make_shared<DeformArgs>();
    CLI::App* sub = app.add_subcommand("deform", "Deform a mesh by a scripted motion with dynamic improvement per step");
    sub->add_option("input", a->input, "Input mesh")->required();
    sub->add_option("-o,--output", a->output, "Output directory (VTU per step, deform.pvd, steps.csv)")->required();
    sub->add_option("--motion", a->motion, "twist|pinch|stretch|bow")->capture_default_str();
    sub->add_option("--steps", a->steps, "Steps from rest to the extreme of the motion")->capture_default_str();
    sub->add_flag("--return", a->back, "Play the motion back to the start (doubles the steps)");
    sub->add_option("--min-angle", a->min_angle, "Lower dihedral bound (degrees)")->capture_default_str();
    sub->add_option("--max-angle", a->max_angle, "Upper dihedral bound (degrees)")->capture_default_str();
    sub->add_option("--schedule", a->schedule, "dynamic|static|none")->capture_default_str();
    add_boundary_options(sub, a->boundary, a->hausdorff, a->hausdorff_abs, a->feature_angle,
                         "the surface each repair starts from");
    sub->add_option("--axis", a->axis, "Motion axis: x|y|z|auto (longest side)")->capture_default_str();
    sub->add_option("--angle", a->angle, "twist: total rotation of the free end (degrees)")->capture_default_str();
    sub->add_option("--fixed-fraction", a->fixed_fraction, "twist: fraction of the length held fixed at the low end")
        ->capture_default_str();
    sub->add_option("--pinch-depth", a->pinch_depth, "pinch: radius reduction at the middle")->capture_default_str();
    sub->add_option("--stretch-factor", a->stretch_factor, "stretch: x f, then x 1/f")->capture_default_str();
    sub->add_option("--bow-amplitude", a->bow_amplitude, "bow: deflection at the middle / length")->capture_default_str();
    sub->add_option("--prepare", a->prepare, "Improve the input first: static|none")->capture_default_str();
    add_passes_option(sub, a->passes, "each step's repair (and --prepare static) passes");
    sub->add_option("--prepare-time", a->prepare_time, "Time limit of the preparation (seconds)")->capture_default_str();
    sub->add_option("--max-substeps", a->max_substeps,
                    "Cap on the safe sub-steps of one step (1: apply each step's motion at once)")
        ->capture_default_str();
    sub->add_option("--min-volume-length", a->min_volume_length,
                    "Spire guard: repairs create no tet with a volume-length measure below this (0: off)")
        ->capture_default_str();
    sub->add_flag("--keep-fixed-tets", a->keep_fixed_tets,
                  "Never flip the tets between fixed vertices (by default a repair may, keeping them in bounds)");
    sub->add_option("--every", a->every, "Write a VTU every this many steps")->capture_default_str();
    sub->add_flag("--no-vtu", a->no_vtu, "Write only steps.csv");
    sub->add_flag("--check", a->check, "Run the consistency checker after every step");
    add_threads_option(sub, a->threads);
    sub->add_flag("--quiet", a->quiet, "No progress, warnings or summary");
    sub->add_flag("--verbose", a->verbose, "Also print the mesher's summary of every repairing step");
    return {sub, [a] { return run_deform(*a); }};
}

}  // namespace remesh::cli

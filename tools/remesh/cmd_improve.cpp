// remesh improve IN -o OUT [options]: static improvement (reference ch. 4).
#include "cli.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_io.hpp>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <unistd.h>

namespace remesh::cli {

namespace {

struct ImproveArgs {
    std::string input, output, stats;
    std::string measure = "biasedminsine";
    std::string boundary = "constrained";
    double bias = 0.7;
    double min_angle = 0, max_angle = 180, time_limit = 0;
    double quadric_offset = 0.8, quadric_scale = 500;
    bool no_smoothing = false, no_edge_removal = false, no_face_removal = false, no_multiface = false;
    bool no_flip22 = false, no_boundary_edge_removal = false, quiet = false, check = false;
    bool no_contraction = false, no_insertion = false, no_boundary_insertion = false;
};

BoundaryMode parse_boundary(const std::string& s) {
    if (s == "fixed") return BoundaryMode::fixed;
    if (s == "constrained") return BoundaryMode::constrained;
    if (s == "quadric") return BoundaryMode::quadric;
    throw OptionError("--boundary must be fixed, constrained or quadric, got '" + s + "'");
}

std::string angles(const QualitySummary& s) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(2) << s.min_dihedral_deg << "-" << s.max_dihedral_deg << " deg";
    return o.str();
}

}  // namespace

Command register_improve(CLI::App& app) {
    auto a = std::make_shared<ImproveArgs>();
    CLI::App* sub = app.add_subcommand("improve", "Improve mesh quality (smoothing, flips, edge and face removal)");
    sub->add_option("input", a->input, "Input mesh")->required();
    sub->add_option("-o,--output", a->output, "Output mesh (format from the extension)")->required();
    sub->add_option("--measure", a->measure, "Objective: minsine|biasedminsine|vlrms3|radiusratio|sqrtradiusratio")
        ->capture_default_str();
    sub->add_option("--bias", a->bias, "Factor on obtuse-angle sines for biasedminsine")->capture_default_str();
    sub->add_option("--min-angle", a->min_angle, "Stop once every dihedral angle is at least this (degrees)");
    sub->add_option("--max-angle", a->max_angle, "... and at most this (degrees)");
    sub->add_option("--time-limit", a->time_limit, "Stop after this many seconds (checked between passes)");
    sub->add_option("--boundary", a->boundary, "Boundary vertices: fixed|constrained|quadric")->capture_default_str();
    sub->add_option("--quadric-offset", a->quadric_offset, "Quadric smoothing alpha")->capture_default_str();
    sub->add_option("--quadric-scale", a->quadric_scale, "Quadric smoothing beta")->capture_default_str();
    sub->add_flag("--no-smoothing", a->no_smoothing, "Disable vertex smoothing");
    sub->add_flag("--no-edge-removal", a->no_edge_removal, "Disable edge removal");
    sub->add_flag("--no-face-removal", a->no_face_removal, "Disable face removal (2-3 flips and multi-face)");
    sub->add_flag("--no-multiface", a->no_multiface, "Disable multi-face removal, keep 2-3 and 2-2 flips");
    sub->add_flag("--no-flip22", a->no_flip22, "Disable 2-2 flips on flat boundaries");
    sub->add_flag("--no-boundary-edge-removal", a->no_boundary_edge_removal, "Disable removal of flat boundary edges");
    sub->add_flag("--no-contraction", a->no_contraction, "Disable edge contraction");
    sub->add_flag("--no-insertion", a->no_insertion, "Disable vertex insertion");
    sub->add_flag("--no-boundary-insertion", a->no_boundary_insertion, "Insert vertices only inside the domain");
    sub->add_option("--stats", a->stats, "Write run statistics as JSON to this file");
    sub->add_flag("--check", a->check, "Run the consistency checker after every pass (slow; debugging)");
    sub->add_flag("-q,--quiet", a->quiet, "Print only errors");
    return {sub, [a]() {
                ImproveOptions o;
                o.quality.measure = parse_measure(a->measure);
                o.quality.obtuse_bias = a->bias;
                o.boundary = parse_boundary(a->boundary);
                o.min_angle_goal = a->min_angle;
                o.max_angle_goal = a->max_angle;
                o.time_limit = a->time_limit;
                o.quadric_offset = a->quadric_offset;
                o.quadric_scale = a->quadric_scale;
                o.smoothing = !a->no_smoothing;
                o.edge_removal = !a->no_edge_removal;
                o.face_removal = !a->no_face_removal;
                o.multi_face_removal = !a->no_multiface && !a->no_face_removal;
                o.flip_22 = !a->no_flip22;
                o.boundary_edge_removal = !a->no_boundary_edge_removal;
                o.check_each_pass = a->check;
                o.contraction = !a->no_contraction;
                o.insertion = !a->no_insertion;
                o.boundary_insertion = !a->no_boundary_insertion;
                mesh_format(a->output);  // reject a bad output extension before the work
                TetMesh mesh = load_mesh(a->input);
                const bool tty = !a->quiet && isatty(STDERR_FILENO);
                ProgressCallback progress = [tty](const std::string&, double, const std::string& status) {
                    if (tty) std::cerr << "\r\033[K" << status << std::flush;
                    return true;
                };
                ImproveResult r = improve_mesh(mesh, o, Logger{}, progress);
                if (tty) std::cerr << "\r\033[K";
                write_mesh(a->output, mesh.to_data());
                if (!a->stats.empty()) {
                    const std::string tmp = a->stats + ".tmp";
                    {
                        std::ofstream f(tmp);
                        f << improve_result_to_json(r) << "\n";
                        if (!f) throw IoError(a->stats, 0, "cannot write statistics");
                    }
                    if (std::rename(tmp.c_str(), a->stats.c_str()) != 0) throw IoError(a->stats, 0, "cannot write statistics");
                }
                if (!a->quiet) {
                    std::cout << "before: " << angles(r.before) << ", " << r.before.tets << " tets\n"
                              << "after:  " << angles(r.after) << ", " << r.after.tets << " tets\n"
                              << std::fixed << std::setprecision(2) << "time:   " << r.seconds << " s (" << r.stop_reason
                              << ")\nwrote " << a->output << "\n";
                }
                return 0;
            }};
}

}  // namespace remesh::cli

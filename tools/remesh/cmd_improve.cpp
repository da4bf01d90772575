// remesh improve IN -o OUT [options]: static improvement (reference ch. 4).
#include "cli.hpp"
#include "improve_flags.hpp"
#include "interrupt.hpp"
#include "process_memory.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>
#include <remesh/tensor_field.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <unistd.h>

namespace remesh::cli {

namespace {

std::string angles(const QualitySummary& s) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(2) << s.min_dihedral_deg << "-" << s.max_dihedral_deg << " deg";
    return o.str();
}

// The run's JSON object with the process's peak memory added.
std::string with_memory(std::string json, const MemoryProbe& memory) {
    std::ostringstream o;
    o << std::setprecision(6) << ", \"peak_rss_mib\": " << memory.peak_rss_mib()
      << ", \"peak_private_mib\": " << memory.peak_private_mib();
    json.insert(json.rfind('}'), o.str());
    return json;
}

}  // namespace

Command register_improve(CLI::App& app) {
    auto a = std::make_shared<ImproveArgs>();
    CLI::App* sub = app.add_subcommand("improve", "Improve mesh quality (smoothing, flips, edge and face removal)");
    sub->add_option("input", a->input, "Input mesh")->required();
    sub->add_option("-o,--output", a->output, "Output mesh (format from the extension)")->required();
    add_improve_flags(sub, *a);
    return {sub, [a]() {
                const MemoryProbe memory;
                ImproveOptions o = improve_options(*a);
                mesh_format(a->output);  // reject a bad output extension before the work
                TetMesh mesh = load_mesh(a->input, nullptr, a->threads);
                apply_mesh_options(o, *a, mesh);
                const bool tty = !a->quiet && isatty(STDERR_FILENO);
                ProgressCallback progress = [tty](const std::string&, double, const std::string& status) {
                    if (tty) std::cerr << "\r\033[K" << status << std::flush;
                    return interrupt_signal() == 0;
                };
                ImproveResult r = improve_mesh(mesh, o, Logger{}, progress);
                if (tty) std::cerr << "\r\033[K";
                check_interrupted("no output written");
                write_mesh(a->output, mesh.to_data());
                if (!a->stats.empty()) {
                    const std::string tmp = a->stats + ".tmp";
                    {
                        std::ofstream f(tmp);
                        f << with_memory(improve_result_to_json(r), memory) << "\n";
                        if (!f) throw IoError(a->stats, 0, "cannot write statistics");
                    }
                    if (std::rename(tmp.c_str(), a->stats.c_str()) != 0) throw IoError(a->stats, 0, "cannot write statistics");
                }
                if (!a->quiet) {
                    if (o.quality.tensor)
                        std::cout << "tensor: " << o.quality.tensor.description() << " (angles in isotropic space)\n";
                    std::cout << "before: " << angles(r.before) << ", " << r.before.tets << " tets\n"
                              << "after:  " << angles(r.after) << ", " << r.after.tets << " tets\n"
                              << std::fixed << std::setprecision(2) << "time:   " << r.seconds << " s (" << r.stop_reason
                              << (r.resize_escape.empty() ? "" : "; resize escape " + r.resize_escape) << ")\n";
                    if (r.size.active) {
                        const auto& b = r.size.before;
                        const auto& e = r.size.after;
                        std::cout << std::setprecision(4) << "edges:  median " << b.median_length << " -> "
                                  << e.median_length << ", in range [" << r.size.shortest << ", " << r.size.longest
                                  << "] x ideal: " << std::setprecision(1) << 100 * b.fraction_in_range << "% -> "
                                  << 100 * e.fraction_in_range << "% (ideal: " << r.size.field << ")\n";
                    }
                    if (r.surface.active) {
                        const SurfaceReport& s = r.surface;
                        std::cout << std::setprecision(3) << std::scientific << "surface: bound " << s.bound
                                  << " (" << s.bound / s.diagonal << " of the diagonal); measured output->input "
                                  << s.output_to_input << ", input->output " << s.input_to_output << ", two-sided "
                                  << s.hausdorff() << "\n"
                                  << std::fixed << std::setprecision(3) << "         volume change "
                                  << 100 * s.volume_change() << "%, " << s.feature_edges << " feature edges, "
                                  << s.segment_vertices << " segment and " << s.corner_vertices << " corner vertices\n";
                    }
                    std::cout << "wrote " << a->output << "\n";
                }
                return 0;
            }};
}

}  // namespace remesh::cli

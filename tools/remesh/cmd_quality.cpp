// remesh quality MESH [--json] [--measure M] [--bias B] [--tensor SPEC]
#include "cli.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/tensor_field.hpp>

#include <iostream>
#include <memory>

namespace remesh::cli {

namespace {
struct QualityArgs {
    std::string input;
    bool json = false;
    std::string measure = "biasedminsine";
    double bias = 0.7;
    std::string tensor;
    int threads = 0;
};
}  // namespace

Command register_quality(CLI::App& app) {
    auto args = std::make_shared<QualityArgs>();
    CLI::App* sub = app.add_subcommand("quality", "Report mesh quality: counts, dihedral angles, worst measures, histogram");
    sub->add_option("mesh", args->input, "Input mesh (.node/.ele, .mesh, .vtu, .vtk)")->required();
    sub->add_flag("--json", args->json, "Print one JSON object instead of a text report");
    sub->add_option("--measure", args->measure,
                    "Measure for the thresholded means: minsine|biasedminsine|vlrms3|radiusratio|sqrtradiusratio")
        ->capture_default_str();
    sub->add_option("--bias", args->bias, "Factor on obtuse-angle sines for biasedminsine")->capture_default_str();
    sub->add_option("--tensor", args->tensor,
                    "Report quality and dihedral angles in isotropic space under a scaling tensor (see remesh improve "
                    "--tensor: stretch:AXIS:S | scale-center | sink | swirl | sine[:...] | matrix:... | FILE)");
    add_threads_option(sub, args->threads);
    return {sub, [args]() {
                QualityOptions q;
                q.measure = parse_measure(args->measure);
                q.obtuse_bias = args->bias;
                BuildReport report;
                TetMesh mesh = load_mesh(args->input, &report, args->threads);
                if (!args->tensor.empty()) q.tensor = parse_tensor_field(args->tensor, mesh.to_data());
                QualitySummary s = summarize_quality(mesh, q, args->threads);
                if (args->json) {
                    std::cout << summary_to_json(s, q) << "\n";
                } else {
                    std::cout << args->input << "\n";
                    if (q.tensor) std::cout << "tensor: " << q.tensor.description() << " (isotropic space)\n";
                    std::cout << summary_to_text(s);
                    if (report.reoriented_tets)
                        std::cout << "note: " << report.reoriented_tets << " tets were listed with negative orientation and reoriented\n";
                    if (report.isolated_vertices)
                        std::cout << "note: " << report.isolated_vertices << " vertices are used by no tet\n";
                }
                return 0;
            }};
}

}  // namespace remesh::cli

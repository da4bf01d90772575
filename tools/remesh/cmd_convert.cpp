// remesh convert IN OUT: any supported format to any other (format from the extension).
#include "cli.hpp"

#include <remesh/mesh_io.hpp>

#include <iostream>
#include <memory>

namespace remesh::cli {

namespace {
struct ConvertArgs {
    std::string input, output;
    bool quiet = false;
    int threads = 0;
};
}  // namespace

Command register_convert(CLI::App& app) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* sub = app.add_subcommand("convert", "Convert a mesh between .node/.ele, .mesh, .vtu and .vtk");
    sub->add_option("input", args->input, "Input mesh")->required();
    sub->add_option("output", args->output, "Output mesh; the format follows the extension")->required();
    sub->add_flag("-q,--quiet", args->quiet, "Print nothing on success");
    add_threads_option(sub, args->threads);
    return {sub, [args]() {
                mesh_format(args->output);  // reject an unknown output extension before reading
                BuildReport report;
                // Validate through TetMesh so that broken input never produces output.
                TetMesh mesh = load_mesh(args->input, &report, args->threads);
                MeshData data = mesh.to_data();
                write_mesh(args->output, data);
                if (!args->quiet) {
                    std::cout << "wrote " << args->output << ": " << data.points.size() << " vertices, " << data.tets.size()
                              << " tets";
                    if (report.reoriented_tets) std::cout << " (" << report.reoriented_tets << " tets reoriented)";
                    std::cout << "\n";
                }
                return 0;
            }};
}

}  // namespace remesh::cli

// quality_report: reads a tet mesh (.node/.ele base name, .mesh, .vtu, .vtk)
// and prints libremesh's quality summary. A minimal client of the installed
// package: only public headers, linked through remesh::remesh.
//
//   quality_report MESH [--json]
//
// Exit codes: 0 success, 1 bad command line, 2 unreadable or invalid mesh.
#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>

#include <cstring>
#include <iostream>

int main(int argc, char** argv) {
    if (argc < 2 || argc > 3 || (argc == 3 && std::strcmp(argv[2], "--json") != 0)) {
        std::cerr << "usage: " << argv[0] << " MESH [--json]\n";
        return 1;
    }
    const bool json = argc == 3;
    try {
        remesh::BuildReport report;
        const remesh::TetMesh mesh = remesh::load_mesh(argv[1], &report);
        const remesh::QualitySummary summary = remesh::summarize_quality(mesh);
        if (json) {
            std::cout << remesh::summary_to_json(summary) << '\n';
        } else {
            std::cout << argv[1] << '\n' << remesh::summary_to_text(summary);
            if (report.reoriented_tets > 0)
                std::cout << "(" << report.reoriented_tets << " tets were listed negatively and reoriented)\n";
        }
    } catch (const remesh::Error& e) {
        std::cerr << "error: " << e.what() << '\n';
        return 2;
    }
    return 0;
}

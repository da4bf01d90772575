// elastic_sim scene files: parse_scene on the JSON text, then the parts
// that need a mesh (prescribed selections resolved on a small mesh, and
// generated meshes when they are small). The documented error is
// SceneError (elastic-sim exit 2).
#include "fuzz_support.hpp"

#include <elastic_sim/scene.hpp>

#include <remesh/mesh_generators.hpp>

namespace {

/// Generated meshes whose build stays within a few milliseconds.
bool small_mesh(const elastic_sim::Scene& s) {
    if (!s.mesh.file.empty() || !s.mesh.generate) return false;
    const elastic_sim::GeneratedMesh& g = *s.mesh.generate;
    if (g.kind == "ball") return g.cells <= 2;
    return static_cast<long>(g.bar_cells[0]) * g.bar_cells[1] * g.bar_cells[2] <= 64;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const remesh::fuzz::ScratchFile dir_marker("scene.json");
    const std::string base_dir = dir_marker.path().substr(0, dir_marker.path().rfind('/'));
    try {
        elastic_sim::Scene scene = elastic_sim::parse_scene(std::string(remesh::fuzz::as_text(data, size)),
                                                            "fuzz.json", base_dir);
        scene.mesh.improve = false;  // the static schedule is not the parser's business
        const remesh::MeshData mesh = small_mesh(scene) ? elastic_sim::build_scene_mesh(scene) : remesh::box_mesh({2, 1, 1});
        remesh::fuzz::check_read_mesh(mesh);
        elastic_sim::resolve_prescribed(scene, mesh);
    } catch (const elastic_sim::SceneError&) {
    }
    return 0;
}

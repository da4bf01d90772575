// Size and tensor fields from a .vtu (--size-field F.vtu, --tensor F.vtu):
// the file is its own background mesh with a point array; whatever VTK
// returns must either be rejected with IoError or give a field that is
// positive (sizes) or SPD (tensors) on the mesh it is used on.
#include "field_checks.hpp"
#include "fuzz_support.hpp"

#include <remesh/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const remesh::fuzz::ScratchFile file("field.vtu");
    const std::string& path = file.write(remesh::fuzz::as_text(data, size));
    const remesh::MeshData& mesh = remesh::fuzz::probe_mesh();
    try {
        remesh::fuzz::check_size_field(remesh::load_size_field(path, mesh), mesh);
    } catch (const remesh::IoError&) {
    }
    try {
        remesh::fuzz::check_tensor_field(remesh::load_tensor_field(path, mesh), mesh);
    } catch (const remesh::IoError&) {
    }
    return 0;
}

// Per-vertex tensor files in text form (--tensor FILE): 6 or 9 numbers per
// vertex of the probe mesh; an accepted file must give an SPD field.
#include "field_checks.hpp"
#include "fuzz_support.hpp"

#include <remesh/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const remesh::fuzz::ScratchFile file("tensors.txt");
    const remesh::MeshData& mesh = remesh::fuzz::probe_mesh();
    try {
        const remesh::TensorField field = remesh::load_tensor_field(file.write(remesh::fuzz::as_text(data, size)), mesh);
        remesh::fuzz::check_tensor_field(field, mesh);
    } catch (const remesh::IoError&) {
    }
    return 0;
}

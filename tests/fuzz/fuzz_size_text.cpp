// Per-vertex size files in text form (--size-field FILE): one length per
// vertex of the probe mesh; an accepted file must give a positive field.
#include "field_checks.hpp"
#include "fuzz_support.hpp"

#include <remesh/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const remesh::fuzz::ScratchFile file("sizes.txt");
    const remesh::MeshData& mesh = remesh::fuzz::probe_mesh();
    try {
        const remesh::SizeField field = remesh::load_size_field(file.write(remesh::fuzz::as_text(data, size)), mesh);
        remesh::fuzz::check_size_field(field, mesh);
    } catch (const remesh::IoError&) {
    }
    return 0;
}

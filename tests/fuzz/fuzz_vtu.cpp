// VTU reader: the file goes through VTK's XML reader (which only takes a
// path, so the input is written to a scratch file), then through our checks
// of what VTK returns (offsets, connectivity, cell types, label arrays).
#include "fuzz_support.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const remesh::fuzz::ScratchFile file("input.vtu");
    try {
        remesh::fuzz::check_read_mesh(remesh::read_mesh(file.write(remesh::fuzz::as_text(data, size))));
    } catch (const remesh::IoError&) {
    }
    return 0;
}

// Legacy VTK (.vtk) reader, ASCII and BINARY, through the in-memory entry
// point behind read_vtk_legacy.
#include "fuzz_support.hpp"

#include "io/formats.hpp"

#include <remesh/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        remesh::fuzz::check_read_mesh(remesh::io::read_vtk_legacy_text("fuzz.vtk", remesh::fuzz::as_text(data, size)));
    } catch (const remesh::IoError&) {
    }
    return 0;
}

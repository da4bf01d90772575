// Medit .mesh reader, through the in-memory entry point behind read_medit.
#include "fuzz_support.hpp"

#include "io/formats.hpp"

#include <remesh/error.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        remesh::fuzz::check_read_mesh(remesh::io::read_medit_text("fuzz.mesh", remesh::fuzz::as_text(data, size)));
    } catch (const remesh::IoError&) {
    }
    return 0;
}

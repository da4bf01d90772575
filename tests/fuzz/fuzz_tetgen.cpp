// TetGen reader: one input holds the .node, .ele and optional .face texts,
// separated by lines "@@" (a string none of the three formats uses), read
// through the in-memory entry point behind read_tetgen.
#include "fuzz_support.hpp"

#include "io/formats.hpp"

#include <remesh/error.hpp>

#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::string_view rest = remesh::fuzz::as_text(data, size);
    std::vector<std::string_view> parts;
    for (std::size_t at; parts.size() < 2 && (at = rest.find("@@\n")) != std::string_view::npos;) {
        parts.push_back(rest.substr(0, at));
        rest.remove_prefix(at + 3);
    }
    parts.push_back(rest);
    const std::string_view node = parts[0];
    const std::string_view ele = parts.size() > 1 ? parts[1] : std::string_view();
    const std::string_view* face = parts.size() > 2 ? &parts[2] : nullptr;
    try {
        remesh::fuzz::check_read_mesh(remesh::io::read_tetgen_text("fuzz", node, ele, face));
    } catch (const remesh::IoError&) {
    }
    return 0;
}

// The option strings the library parses for the CLI: the first byte picks
// the flag, the rest is its value.
//   0 --size        check_size_spec / parse_size_field
//   1 --size-ramp   the same with "ramp:" in front (as the CLI does)
//   2 --size-point  the same with "point:" in front
//   3 --tensor      parse_tensor_field (built-in specs; file names are the
//                   file targets' business, so values naming a file are skipped)
//   4 --size-range  CLI11's conversion of "S,L" (as `remesh improve` declares
//                   the option), then validate_improve_options
// A value must give OptionError (CLI11: ParseError, for --size-range) or a
// field that is positive / SPD on the probe mesh; check_size_spec must agree
// with parse_size_field.
#include "field_checks.hpp"
#include "fuzz_support.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/tet_mesh.hpp>

#include <CLI/CLI.hpp>

#include <cmath>
#include <sys/stat.h>
#include <vector>

namespace {

using remesh::fuzz::finding;

void size_spec(const std::string& spec) {
    static const remesh::TetMesh mesh = remesh::TetMesh::from_data(remesh::fuzz::probe_mesh());
    bool checked = false;
    try {
        remesh::check_size_spec(spec);
        checked = true;
    } catch (const remesh::OptionError&) {
    }
    try {
        const remesh::SizeField field = remesh::parse_size_field(spec, mesh);
        if (!checked) finding("check_size_spec rejects a spec that parse_size_field accepts");
        remesh::fuzz::check_size_field(field, remesh::fuzz::probe_mesh());
    } catch (const remesh::OptionError&) {
        if (checked) finding("check_size_spec accepts a spec that parse_size_field rejects on the probe mesh");
    }
}

void tensor_spec(const std::string& spec) {
    struct stat st {};
    if (spec.find('/') != std::string::npos || ::stat(spec.c_str(), &st) == 0) return;
    try {
        remesh::fuzz::check_tensor_field(remesh::parse_tensor_field(spec, remesh::fuzz::probe_mesh()),
                                         remesh::fuzz::probe_mesh());
    } catch (const remesh::OptionError&) {
    }
}

void size_range(const std::string& value) {
    CLI::App app;
    std::vector<double> range;
    app.add_option("--size-range", range)->delimiter(',')->expected(2);
    try {
        app.parse(std::vector<std::string>{value, "--size-range"});  // parse() takes them in reverse
    } catch (const CLI::ParseError&) {
        return;
    }
    if (range.size() != 2) finding("--size-range accepted " + std::to_string(range.size()) + " values");
    remesh::ImproveOptions o;
    o.sizes.keep_input = true;  // a size range needs a size target
    o.sizes.shortest = range[0];
    o.sizes.longest = range[1];
    try {
        remesh::validate_improve_options(o);
    } catch (const remesh::OptionError&) {
        return;
    }
    // 0 is each bound's documented default; any other value must be in range.
    const bool shortest_ok = o.sizes.shortest == 0 || (o.sizes.shortest > 0 && o.sizes.shortest <= 1);
    const bool longest_ok = o.sizes.longest == 0 || (o.sizes.longest >= 1 && std::isfinite(o.sizes.longest));
    if (!shortest_ok || !longest_ok) finding("validate_improve_options accepts the size range " + value);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::string value(remesh::fuzz::as_text(data + 1, size - 1));
    switch (data[0] % 5) {
        case 0: size_spec(value); break;
        case 1: size_spec("ramp:" + value); break;
        case 2: size_spec("point:" + value); break;
        case 3: tensor_spec(value); break;
        default: size_range(value); break;
    }
    return 0;
}

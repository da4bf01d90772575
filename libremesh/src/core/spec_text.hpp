#pragma once
// Pieces of the textual field specs (parse_tensor_field, parse_size_field):
// fields separated by ':' and ','; numbers, axes and points whose errors
// name the whole spec. Internal header.
#include <remesh/error.hpp>
#include <remesh/types.hpp>

#include <cstddef>

#include <string>
#include <vector>

namespace remesh::spec {

/// `text` cut at every `sep` (n separators give n + 1 fields, empty ones kept).
std::vector<std::string> split(const std::string& text, char sep);

/// The error context of one spec: "<kind> '<spec>'" (e.g. "tensor 'stretch:x:3'").
struct Context {
    std::string kind, spec;
    [[noreturn]] void fail(const std::string& what) const;
};

/// A finite number; `what` names it in the error ("factor", "coordinate").
double number(const std::string& text, const Context& ctx, const char* what);
/// x|y|z (or 0|1|2) as 0..2.
int axis(const std::string& text, const Context& ctx);
/// X,Y,Z; `what` names it in the error ("the center").
Vec3 point(const std::string& text, const Context& ctx, const char* what);

/// The value among `values` whose name_of() is `text` (exact, lower case:
/// the names are the CLI's and Python's option values); otherwise an
/// OptionError "unknown <kind> '<text>' (valid: a, b, c)".
template <class E, std::size_t N>
E choice(const std::string& text, const E (&values)[N], const char* (*name_of)(E), const char* kind) {
    std::string valid;
    for (E v : values) {
        if (text == name_of(v)) return v;
        valid += (valid.empty() ? "" : ", ") + std::string(name_of(v));
    }
    throw OptionError("unknown " + std::string(kind) + " '" + text + "' (valid: " + valid + ")");
}

}  // namespace remesh::spec

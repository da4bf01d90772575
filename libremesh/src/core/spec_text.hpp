#pragma once
// Pieces of the textual field specs (parse_tensor_field, parse_size_field):
// fields separated by ':' and ','; numbers, axes and points whose errors
// name the whole spec. Internal header.
#include <remesh/types.hpp>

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

}  // namespace remesh::spec

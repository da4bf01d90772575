#include "core/spec_text.hpp"

#include <remesh/error.hpp>

#include <cmath>
#include <exception>

namespace remesh::spec {

std::vector<std::string> split(const std::string& text, char sep) {
    std::vector<std::string> out(1);
    for (char c : text) {
        if (c == sep) out.emplace_back();
        else out.back() += c;
    }
    return out;
}

void Context::fail(const std::string& what) const { throw OptionError(kind + " '" + spec + "': " + what); }

double number(const std::string& text, const Context& ctx, const char* what) {
    try {
        std::size_t used = 0;
        const double x = std::stod(text, &used);
        if (used == text.size() && std::isfinite(x)) return x;
    } catch (const std::exception&) {
    }
    ctx.fail(std::string(what) + " '" + text + "' is not a number");
}

int axis(const std::string& text, const Context& ctx) {
    if (text == "x" || text == "X" || text == "0") return 0;
    if (text == "y" || text == "Y" || text == "1") return 1;
    if (text == "z" || text == "Z" || text == "2") return 2;
    ctx.fail("axis must be x, y or z, got '" + text + "'");
}

Vec3 point(const std::string& text, const Context& ctx, const char* what) {
    const auto c = split(text, ',');
    if (c.size() != 3) ctx.fail(std::string(what) + " must be X,Y,Z, got '" + text + "'");
    return {number(c[0], ctx, "coordinate"), number(c[1], ctx, "coordinate"), number(c[2], ctx, "coordinate")};
}

}  // namespace remesh::spec

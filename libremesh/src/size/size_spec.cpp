// parse_size_field / check_size_spec (size_field.hpp): the textual size
// specs of the command line, parsed next to the tensor specs' pieces
// (core/spec_text.hpp).
#include <remesh/error.hpp>
#include <remesh/size_field.hpp>

#include "core/spec_text.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <sstream>

namespace remesh {

namespace {

// A size spec taken apart; the mesh-dependent parts (median, extent) stay open.
struct SizeSpec {
    enum class Kind { constant, median_multiple, ramp, point } kind = Kind::constant;
    double value = 0.0;                 // constant length or median factor
    int axis = 0;
    double l0 = 0.0, l1 = 0.0;          // ramp lengths
    std::optional<double> c0, c1;       // ramp coordinates (default: the mesh's extent)
    Vec3 center = Vec3::Zero();
    double near = 0.0, far = 0.0, radius = 0.0;
};

SizeSpec parse(const std::string& text) {
    const spec::Context ctx{"size", text};
    if (text.empty()) ctx.fail("empty (expected L, Fx, ramp:AXIS:L0:L1[:C0:C1] or point:X,Y,Z:NEAR:FAR:R)");
    const auto p = spec::split(text, ':');
    SizeSpec s;
    if (p[0] == "ramp") {
        if (p.size() != 4 && p.size() != 6) ctx.fail("expected AXIS:L0:L1 or AXIS:L0:L1:C0:C1 after ramp:");
        s.kind = SizeSpec::Kind::ramp;
        s.axis = spec::axis(p[1], ctx);
        s.l0 = spec::number(p[2], ctx, "length");
        s.l1 = spec::number(p[3], ctx, "length");
        if (p.size() == 6) s.c0 = spec::number(p[4], ctx, "coordinate"), s.c1 = spec::number(p[5], ctx, "coordinate");
        return s;
    }
    if (p[0] == "point") {
        if (p.size() != 5) ctx.fail("expected X,Y,Z:NEAR:FAR:RADIUS after point:");
        s.kind = SizeSpec::Kind::point;
        s.center = spec::point(p[1], ctx, "the center");
        s.near = spec::number(p[2], ctx, "length");
        s.far = spec::number(p[3], ctx, "length");
        s.radius = spec::number(p[4], ctx, "radius");
        return s;
    }
    if (p.size() != 1) ctx.fail("expected L, Fx, ramp:AXIS:L0:L1[:C0:C1] or point:X,Y,Z:NEAR:FAR:R");
    std::string t = text;
    if (t.back() == 'x' || t.back() == 'X') {  // a multiple of the median edge length
        t.pop_back();
        s.kind = SizeSpec::Kind::median_multiple;
    }
    s.value = spec::number(t, ctx, s.kind == SizeSpec::Kind::constant ? "length" : "factor");
    if (!(s.value > 0)) ctx.fail(s.kind == SizeSpec::Kind::constant ? "the length must be positive" : "the factor must be positive");
    return s;
}

}  // namespace

// Everything that does not depend on the mesh is checked by building the
// field with stand-ins for the mesh's extent: the lengths, the radius and
// given ramp coordinates go through the same validation as in
// parse_size_field, so a spec that passes here fails later only because of
// the mesh (a flat extent along the ramp's axis).
void check_size_spec(const std::string& spec) {
    const SizeSpec s = parse(spec);
    if (s.kind == SizeSpec::Kind::ramp)
        (void)SizeField::linear_ramp(s.axis, s.c0.value_or(0.0), s.c1.value_or(1.0), s.l0, s.l1);
    if (s.kind == SizeSpec::Kind::point) (void)SizeField::near_point(s.center, s.near, s.far, s.radius);
}

SizeField parse_size_field(const std::string& text, const TetMesh& mesh) {
    const SizeSpec s = parse(text);
    switch (s.kind) {
        case SizeSpec::Kind::constant: return SizeField::constant(s.value);
        case SizeSpec::Kind::median_multiple: {
            const double median = median_edge_length(mesh);
            SizeField field = SizeField::constant(s.value * median);
            std::ostringstream d;
            d << "constant " << s.value * median << " (" << s.value << " x median " << median << ")";
            field.set_description(d.str());
            return field;
        }
        case SizeSpec::Kind::ramp: {
            double c0 = std::numeric_limits<double>::infinity(), c1 = -c0;
            if (s.c0) {
                c0 = *s.c0, c1 = *s.c1;
            } else {
                for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
                    if (mesh.vertex_alive(v)) c0 = std::min(c0, mesh.point(v)[s.axis]), c1 = std::max(c1, mesh.point(v)[s.axis]);
            }
            return SizeField::linear_ramp(s.axis, c0, c1, s.l0, s.l1);
        }
        case SizeSpec::Kind::point: return SizeField::near_point(s.center, s.near, s.far, s.radius);
    }
    return {};
}

}  // namespace remesh

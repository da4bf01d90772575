// Scaling-tensor fields E(x) (reference ch. 7): constant, the built-in
// examples of §7.2 (Figs. 7.1-7.3), callbacks, per-vertex values interpolated
// in a background mesh, file readers and the --tensor spec parser.
#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/tensor_field.hpp>

#include "core/spec_text.hpp"

#include "geometry/tet_locator.hpp"
#include "io/text_input.hpp"
#include "io/vtu_point_array.hpp"


#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace remesh {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double x) {
    std::ostringstream o;
    o << x;
    return o.str();
}

bool positive_finite(double x) { return std::isfinite(x) && x > 0; }

std::string point_text(const Vec3& c) { return "(" + num(c.x()) + ", " + num(c.y()) + ", " + num(c.z()) + ")"; }

/// E = S1 u uᵀ + S2 (I − u uᵀ): eq. 7.1 with u_1 = u and S2 = S3.
inline Mat3 axial(const Vec3& u, double along, double across) {
    return across * Mat3::Identity() + (along - across) * (u * u.transpose());
}

/// The symmetric matrix of 6 components XX YY ZZ XY YZ XZ (VTK's order) or
/// of 9 row-major components.
Mat3 from_components(const double* c, int n) {
    Mat3 E;
    if (n == 6) {
        E << c[0], c[3], c[5],  //
            c[3], c[1], c[4],   //
            c[5], c[4], c[2];
    } else {
        E << c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8];
    }
    return E;
}

Mat3 symmetrized(const Mat3& E) { return 0.5 * (E + E.transpose()); }

/// Barycentric interpolation of per-vertex tensors in a background mesh.
class TensorInterpolator {
public:
    TensorInterpolator(const MeshData& mesh, std::vector<Mat3> values)
        : m_values(std::move(values)), m_tets(mesh.tets), m_locator(entries(mesh)) {
        if (m_locator.empty()) throw OptionError("tensor field: the background mesh has no tet");
    }
    Mat3 operator()(const Vec3& x) const {
        if (!x.allFinite()) return Mat3::Identity();
        const TetLocator::Location loc = m_locator.locate(x);
        if (loc.id < 0) return Mat3::Identity();
        const TetVertices& t = m_tets[static_cast<std::size_t>(loc.id)];
        Mat3 E = Mat3::Zero();
        for (int i = 0; i < 4; ++i) E += loc.weights[static_cast<std::size_t>(i)] * m_values[static_cast<std::size_t>(t[i])];
        return E;
    }

private:
    static std::vector<TetLocator::Entry> entries(const MeshData& mesh) {
        std::vector<TetLocator::Entry> e;
        e.reserve(mesh.tets.size());
        for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
            const TetVertices& t = mesh.tets[i];
            e.push_back({static_cast<int>(i),
                         {mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]}});
        }
        return e;
    }
    std::vector<Mat3> m_values;
    std::vector<TetVertices> m_tets;
    TetLocator m_locator;
};

std::vector<Mat3> read_vtu_tensors(const std::string& path, const std::string& wanted, std::size_t vertices) {
    io::PointArraySpec spec;
    spec.components = {6, 9};
    spec.default_names = {"tensor", "E", "scaling_tensor"};
    spec.content = "tensors";
    spec.naming_hint = "name it 'tensor' (6 or 9 components)";
    spec.expected_components = "6 (XX YY ZZ XY YZ XZ) or 9";
    const io::PointArray array = io::read_vtu_point_array(path, wanted, vertices, spec);
    std::vector<Mat3> out(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
        const Mat3 E = from_components(&array.values[i * array.components], array.components);
        const std::string why = tensor_problem(E);
        if (!why.empty())
            throw IoError(path, 0, "point array '" + array.name + "': tensor of vertex " + std::to_string(i) + " is " + why);
        out[i] = symmetrized(E);
    }
    return out;
}

std::vector<Mat3> read_text_tensors(const std::string& path, std::size_t vertices) {
    const io::FileText text = io::read_file(path);
    io::Tokenizer tok(path, text.view(), true);
    std::vector<Mat3> out;
    out.reserve(vertices);
    int per_line = 0;
    while (tok.skip_space()) {
        double c[9];
        int n = 0;
        c[n++] = tok.next_finite("tensor component");
        const long line = tok.token_line();
        while (tok.more_on_line()) {
            if (n == 9) throw IoError(path, line, "more than 9 numbers on a line (expected 6 or 9 per vertex)");
            c[n++] = tok.next_finite("tensor component", true);
        }
        if (n != 6 && n != 9)
            throw IoError(path, line, "found " + std::to_string(n) +
                                          " numbers, expected 6 (XX YY ZZ XY YZ XZ) or 9 (row-major) per vertex");
        if (per_line == 0) per_line = n;
        if (n != per_line)
            throw IoError(path, line, "found " + std::to_string(n) + " numbers, the first line has " +
                                          std::to_string(per_line));
        if (out.size() == vertices)
            throw IoError(path, line, "more tensors than vertices (expected " + std::to_string(vertices) + ")");
        const Mat3 E = from_components(c, n);
        const std::string why = tensor_problem(E);
        if (!why.empty())
            throw IoError(path, line, "tensor of vertex " + std::to_string(out.size()) + " is " + why);
        out.push_back(symmetrized(E));
    }
    if (out.size() != vertices)
        throw IoError(path, tok.line(), "found " + std::to_string(out.size()) + " tensors, expected " +
                                            std::to_string(vertices) + " (one per vertex)");
    return out;
}

using spec::split;

// The tensor spec's error context for the shared spec pieces (core/spec_text.hpp).
double spec_number(const std::string& text, const std::string& spec_text, const char* what) {
    return spec::number(text, {"tensor", spec_text}, what);
}

Vec3 spec_point(const std::string& text, const std::string& spec_text) {
    return spec::point(text, {"tensor", spec_text}, "the center");
}

const char* kSpecForms =
    "stretch:AXIS:S, scale-center[:X,Y,Z], sink[:X,Y,Z], swirl[:X,Y,Z], sine[:along|normal[:S[:A[:L]]]], "
    "matrix:XX,YY,ZZ,XY,YZ,XZ, or a file of per-vertex tensors";

/// A built-in field must be SPD wherever the library evaluates it on the
/// mesh: at the vertices, edge midpoints (lengths) and barycenters
/// (quality). Valid parameters can still leave that range on a given mesh
/// (a sink centred 1e307 away: anisotropy beyond what a double resolves).
TensorField checked_on(TensorField field, const MeshData& mesh, const std::string& spec) {
    auto check = [&](const Vec3& x) {
        const std::string why = tensor_problem(field(x));
        if (!why.empty()) throw OptionError("tensor '" + spec + "' is " + why + " at " + point_text(x) + " of the mesh");
    };
    for (const Vec3& x : mesh.points) check(x);
    for (const TetVertices& t : mesh.tets) {
        Vec3 sum = Vec3::Zero();
        for (int a = 0; a < 4; ++a) {
            sum += mesh.points[t[a]];
            for (int b = a + 1; b < 4; ++b) check(0.5 * (mesh.points[t[a]] + mesh.points[t[b]]));
        }
        check(0.25 * sum);
    }
    return field;
}

}  // namespace

std::string tensor_problem(const Mat3& E) {
    if (!E.allFinite()) return "not finite";
    const double scale = E.cwiseAbs().maxCoeff();
    if (!(scale > 0)) return "zero, not positive definite";
    if ((E - E.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) return "not symmetric";
    const Eigen::SelfAdjointEigenSolver<Mat3> es(symmetrized(E), Eigen::EigenvaluesOnly);
    const double lo = es.eigenvalues().minCoeff();
    if (!(lo > 1e-14 * scale)) return "not positive definite (smallest eigenvalue " + num(lo) + ")";
    return {};
}

TensorField TensorField::constant(const Mat3& E) {
    const std::string why = tensor_problem(E);
    if (!why.empty()) throw OptionError("constant scaling tensor is " + why);
    TensorField f;
    f.m_constant = true;
    f.m_value = symmetrized(E);
    std::ostringstream d;
    d << "constant [" << E(0, 0) << " " << E(1, 1) << " " << E(2, 2) << " " << E(0, 1) << " " << E(1, 2) << " "
      << E(0, 2) << "]";
    f.m_description = d.str();
    return f;
}

TensorField TensorField::stretch(int axis, double factor) {
    if (axis < 0 || axis > 2) throw OptionError("tensor stretch axis must be x, y or z (0-2), got " + std::to_string(axis));
    if (!positive_finite(factor)) throw OptionError("tensor stretch factor must be a positive number, got " + num(factor));
    Mat3 E = Mat3::Identity();
    E(axis, axis) = factor;
    TensorField f = constant(E);
    f.m_description = std::string("stretch ") + "xyz"[axis] + " " + num(factor);
    return f;
}

TensorField TensorField::scale_center(const Vec3& center) {
    if (!center.allFinite()) throw OptionError("tensor scale-center: the center must be finite");
    TensorField f;
    // §7.2, Fig. 7.1c: S_c(x) = 1 / (|x| + 0.5), E_c = S_c I.
    f.m_f = [center](const Vec3& x) { return Mat3(Mat3::Identity() / ((x - center).stableNorm() + 0.5)); };
    f.m_description = "scale-center " + point_text(center);
    return f;
}

TensorField TensorField::sink(const Vec3& center) {
    if (!center.allFinite()) throw OptionError("tensor sink: the center must be finite");
    TensorField f;
    // §7.2, Fig. 7.2b: S_s = 1 + sqrt|x|, E = [u_r u_s u_t] diag(1, S_s, S_s) [..]ᵀ.
    f.m_f = [center](const Vec3& x) {
        const Vec3 r = x - center;
        const double n = r.stableNorm();  // no overflow for far centers
        const double s = 1.0 + std::sqrt(n);
        if (!(n > 0)) return Mat3(Mat3::Identity());
        return axial(r / n, 1.0, s);
    };
    f.m_description = "sink " + point_text(center);
    return f;
}

TensorField TensorField::swirl(const Vec3& center) {
    if (!center.allFinite()) throw OptionError("tensor swirl: the center must be finite");
    TensorField f;
    // §7.2, Fig. 7.2c: diag(S_s, 1, 1) in the radial basis.
    f.m_f = [center](const Vec3& x) {
        const Vec3 r = x - center;
        const double n = r.stableNorm();  // no overflow for far centers
        const double s = 1.0 + std::sqrt(n);
        if (!(n > 0)) return Mat3(Mat3::Identity());
        return axial(r / n, s, 1.0);
    };
    f.m_description = "swirl " + point_text(center);
    return f;
}

TensorField TensorField::sine(double stretch, double amplitude, double wavelength, bool along_wave) {
    if (!positive_finite(stretch)) throw OptionError("tensor sine: the stretch must be a positive number, got " + num(stretch));
    if (!std::isfinite(amplitude)) throw OptionError("tensor sine: the amplitude must be finite");
    if (!positive_finite(wavelength))
        throw OptionError("tensor sine: the wavelength must be a positive number, got " + num(wavelength));
    TensorField f;
    const double k = 2.0 * kPi / wavelength;
    // Fig. 7.3: the wave z = A sin(kx); (a) oriented along it, (b) normal to it.
    f.m_f = [=](const Vec3& x) {
        const double slope = amplitude * k * std::cos(k * x.x());
        const Vec3 u = along_wave ? Vec3(1.0, 0.0, slope) : Vec3(-slope, 0.0, 1.0);
        return axial(u.normalized(), stretch, 1.0);
    };
    f.m_description = std::string("sine ") + (along_wave ? "along" : "normal") + " stretch " + num(stretch) +
                      " amplitude " + num(amplitude) + " wavelength " + num(wavelength);
    return f;
}

TensorField TensorField::from_function(Function fn, std::string description, bool constant) {
    if (!fn) throw OptionError("tensor field callback is empty");
    TensorField f;
    if (constant) {
        const Mat3 E = fn(Vec3::Zero());
        f = TensorField::constant(E);
    } else {
        f.m_f = std::move(fn);
    }
    f.m_description = std::move(description);
    return f;
}

TensorField TensorField::from_vertex_values(const MeshData& mesh, std::vector<Mat3> values) {
    if (values.size() != mesh.points.size())
        throw OptionError("tensor field has " + std::to_string(values.size()) + " tensors for " +
                          std::to_string(mesh.points.size()) + " vertices");
    for (std::size_t i = 0; i < values.size(); ++i) {
        const std::string why = tensor_problem(values[i]);
        if (!why.empty()) throw OptionError("tensor of vertex " + std::to_string(i) + " is " + why);
        values[i] = symmetrized(values[i]);
    }
    for (const TetVertices& t : mesh.tets)
        for (VertexId v : t)
            if (v < 0 || static_cast<std::size_t>(v) >= mesh.points.size())
                throw OptionError("tensor field background mesh has a bad vertex index " + std::to_string(v));
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if (!mesh.points[i].allFinite())
            throw OptionError("tensor field background mesh: vertex " + std::to_string(i) + " has a non-finite coordinate");
    auto interp = std::make_shared<const TensorInterpolator>(mesh, std::move(values));
    TensorField f;
    f.m_f = [interp](const Vec3& x) { return (*interp)(x); };
    f.m_description = "vertex values (" + std::to_string(mesh.points.size()) + " vertices)";
    return f;
}

std::vector<Mat3> read_vertex_tensors(const std::string& path, std::size_t vertices, const std::string& array) {
    if (io::has_vtu_extension(path)) {
        read_mesh(path);  // full validation of the file first
        return read_vtu_tensors(path, array, vertices);
    }
    if (!array.empty()) throw IoError(path, 0, "an array name applies to .vtu tensor files only");
    return read_text_tensors(path, vertices);
}

TensorField load_tensor_field(const std::string& path, const MeshData& mesh, const std::string& array) {
    if (io::has_vtu_extension(path)) {
        const MeshData background = read_mesh(path);
        std::vector<Mat3> tensors = read_vtu_tensors(path, array, background.points.size());
        try {
            TensorField f = TensorField::from_vertex_values(background, std::move(tensors));
            f.set_description("vertex values (" + path + ")");
            return f;
        } catch (const OptionError& e) {
            throw IoError(path, 0, e.what());  // the file's own background mesh is unusable
        }
    }
    TensorField f = TensorField::from_vertex_values(mesh, read_vertex_tensors(path, mesh.points.size(), array));
    f.set_description("vertex values (" + path + ")");
    return f;
}

TensorField parse_tensor_field(const std::string& spec, const MeshData& mesh) {
    if (spec.empty()) throw OptionError(std::string("empty tensor spec (expected ") + kSpecForms + ")");
    const auto p = split(spec, ':');
    const std::string& kind = p[0];
    auto center = [&](const char* name) {
        if (p.size() > 2) throw OptionError("tensor '" + spec + "': expected " + name + "[:X,Y,Z]");
        return p.size() == 2 ? spec_point(p[1], spec) : Vec3(Vec3::Zero());
    };
    if (kind == "stretch") {
        if (p.size() != 3) throw OptionError("tensor '" + spec + "': expected stretch:AXIS:S, e.g. stretch:x:3");
        const int axis = spec::axis(p[1], {"tensor", spec});
        const double s = spec_number(p[2], spec, "factor");
        if (!(s > 0)) throw OptionError("tensor '" + spec + "': the factor must be positive, got '" + p[2] + "'");
        return TensorField::stretch(axis, s);
    }
    if (kind == "scale-center") return checked_on(TensorField::scale_center(center("scale-center")), mesh, spec);
    if (kind == "sink") return checked_on(TensorField::sink(center("sink")), mesh, spec);
    if (kind == "swirl") return checked_on(TensorField::swirl(center("swirl")), mesh, spec);
    if (kind == "sine") {
        if (p.size() > 5) throw OptionError("tensor '" + spec + "': expected sine[:along|normal[:S[:A[:L]]]]");
        bool along = true;
        if (p.size() > 1) {
            if (p[1] == "along") along = true;
            else if (p[1] == "normal") along = false;
            else throw OptionError("tensor '" + spec + "': the orientation must be 'along' or 'normal', got '" + p[1] + "'");
        }
        const double s = p.size() > 2 ? spec_number(p[2], spec, "stretch") : 3.0;
        const double a = p.size() > 3 ? spec_number(p[3], spec, "amplitude") : 0.25;
        const double l = p.size() > 4 ? spec_number(p[4], spec, "wavelength") : 1.0;
        if (!(s > 0)) throw OptionError("tensor '" + spec + "': the stretch must be positive");
        if (!(l > 0)) throw OptionError("tensor '" + spec + "': the wavelength must be positive");
        return checked_on(TensorField::sine(s, a, l, along), mesh, spec);
    }
    if (kind == "matrix") {
        if (p.size() != 2) throw OptionError("tensor '" + spec + "': expected matrix:XX,YY,ZZ,XY,YZ,XZ (or 9 numbers)");
        const auto c = split(p[1], ',');
        if (c.size() != 6 && c.size() != 9)
            throw OptionError("tensor '" + spec + "': expected 6 (XX,YY,ZZ,XY,YZ,XZ) or 9 numbers, got " +
                              std::to_string(c.size()));
        double v[9];
        for (std::size_t i = 0; i < c.size(); ++i) v[i] = spec_number(c[i], spec, "component");
        const Mat3 E = from_components(v, static_cast<int>(c.size()));
        const std::string why = tensor_problem(E);
        if (!why.empty()) throw OptionError("tensor '" + spec + "' is " + why);
        return TensorField::constant(E);
    }
    if (!io::is_regular_file(spec))
        throw OptionError("tensor '" + spec + "' is neither a built-in field nor an existing file (expected " +
                          kSpecForms + ")");
    return load_tensor_field(spec, mesh);
}

}  // namespace remesh

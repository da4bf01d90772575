// Size fields (reference ch. 6): constant, analytic, callback and per-vertex
// (barycentric interpolation in a background mesh), file readers, edge-length
// summaries.
#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>

#include "io/text_input.hpp"
#include "size/size_limits.hpp"
#include "io/vtu_point_array.hpp"


#include <Eigen/LU>

#include <algorithm>
#include <numeric>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace remesh {

namespace {

bool positive_finite(double x) { return std::isfinite(x) && x > 0; }

std::string num(double x) {
    std::ostringstream o;
    o << x;
    return o.str();
}

// Barycentric interpolation of per-vertex values in a tet mesh, with a
// uniform grid of tet bounding boxes for point location.
class VertexInterpolator {
public:
    VertexInterpolator(const MeshData& mesh, std::vector<double> values) : m_values(std::move(values)) {
        const auto& P = mesh.points;
        m_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 hi = -m_lo;
        for (const Vec3& p : P) {
            m_lo = m_lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
        for (const TetVertices& t : mesh.tets) {
            Mat3 m;
            m.col(0) = P[t[1]] - P[t[0]];
            m.col(1) = P[t[2]] - P[t[0]];
            m.col(2) = P[t[3]] - P[t[0]];
            if (!(std::abs(m.determinant()) > 0)) continue;  // degenerate: never used
            m_tets.push_back({t, P[t[0]], m.inverse()});
        }
        if (m_tets.empty()) throw OptionError("size field: the background mesh has no non-degenerate tet");
        const double n = static_cast<double>(m_tets.size());
        const int res = std::clamp(static_cast<int>(std::ceil(std::cbrt(n / 2.0))), 1, 96);
        const Vec3 ext = (hi - m_lo).cwiseMax(Vec3::Constant(1e-300));
        const double h = std::max({ext.x(), ext.y(), ext.z()}) / res;
        for (int k = 0; k < 3; ++k) m_res[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / h)));
        m_h = h;
        std::vector<std::vector<int>> cells(static_cast<size_t>(m_res[0]) * m_res[1] * m_res[2]);
        for (int i = 0; i < static_cast<int>(m_tets.size()); ++i) {
            Vec3 lo = P[m_tets[i].v[0]], up = lo;
            for (int j = 1; j < 4; ++j) {
                lo = lo.cwiseMin(P[m_tets[i].v[j]]);
                up = up.cwiseMax(P[m_tets[i].v[j]]);
            }
            const auto a = cell_of(lo), b = cell_of(up);
            for (int x = a[0]; x <= b[0]; ++x)
                for (int y = a[1]; y <= b[1]; ++y)
                    for (int z = a[2]; z <= b[2]; ++z) cells[index(x, y, z)].push_back(i);
        }
        m_offsets.assign(cells.size() + 1, 0);
        for (size_t c = 0; c < cells.size(); ++c) m_offsets[c + 1] = m_offsets[c] + static_cast<int>(cells[c].size());
        m_items.reserve(m_offsets.back());
        for (const auto& c : cells) m_items.insert(m_items.end(), c.begin(), c.end());
    }

    double operator()(const Vec3& x) const {
        const auto c = cell_of(x);
        double best = -std::numeric_limits<double>::infinity();
        int best_tet = -1, first_candidate = -1;
        Eigen::Vector4d best_l = Eigen::Vector4d::Zero();
        const int max_ring = std::max({m_res[0], m_res[1], m_res[2]});
        for (int r = 0; r <= max_ring; ++r) {
            for (int dx = -r; dx <= r; ++dx)
                for (int dy = -r; dy <= r; ++dy)
                    for (int dz = -r; dz <= r; ++dz) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;  // shell only
                        const int X = c[0] + dx, Y = c[1] + dy, Z = c[2] + dz;
                        if (X < 0 || Y < 0 || Z < 0 || X >= m_res[0] || Y >= m_res[1] || Z >= m_res[2]) continue;
                        const int ci = index(X, Y, Z);
                        for (int k = m_offsets[ci]; k < m_offsets[ci + 1]; ++k) {
                            if (first_candidate < 0) first_candidate = m_items[k];
                            const Tet& t = m_tets[m_items[k]];
                            const Vec3 l = t.inv * (x - t.origin);
                            const Eigen::Vector4d bl(1.0 - l.sum(), l[0], l[1], l[2]);
                            const double mn = bl.minCoeff();
                            if (mn > best) {
                                best = mn;
                                best_tet = m_items[k];
                                best_l = bl;
                            }
                        }
                    }
            // Inside a tet (up to rounding): done. Outside everything: the
            // best candidate once the search has looked one ring further.
            if (best >= -1e-12 || (best_tet >= 0 && r >= 1)) break;
        }
        // No finite barycentrics anywhere (only degenerate tets near x, or
        // a non-finite x): the first candidate's corners, equally weighted.
        if (best_tet < 0 || !std::isfinite(best)) {
            best_tet = first_candidate;
            best_l = Eigen::Vector4d::Constant(0.25);
        }
        if (best_tet < 0)  // no tet at all: the mean value
            return m_values.empty() ? 1.0 : std::accumulate(m_values.begin(), m_values.end(), 0.0) / m_values.size();
        const Tet& t = m_tets[best_tet];
        best_l = best_l.cwiseMax(0.0);
        best_l /= best_l.sum();
        double v = 0;
        for (int i = 0; i < 4; ++i) v += best_l[i] * m_values[t.v[i]];
        return v;
    }

private:
    struct Tet {
        TetVertices v;
        Vec3 origin;
        Mat3 inv;
    };
    std::array<int, 3> cell_of(const Vec3& x) const {
        std::array<int, 3> c{};
        for (int k = 0; k < 3; ++k) {
            const double f = (x[k] - m_lo[k]) / m_h;
            c[k] = std::isfinite(f) ? std::clamp(static_cast<int>(std::floor(f)), 0, m_res[k] - 1) : 0;
        }
        return c;
    }
    int index(int x, int y, int z) const { return (x * m_res[1] + y) * m_res[2] + z; }

    std::vector<double> m_values;
    std::vector<Tet> m_tets;
    Vec3 m_lo;
    double m_h = 1.0;
    int m_res[3] = {1, 1, 1};
    std::vector<int> m_offsets, m_items;
};

std::vector<double> read_vtu_point_array(const std::string& path, const std::string& wanted, std::size_t vertices) {
    io::PointArraySpec spec;
    spec.components = {1};
    spec.default_names = {"size", "sizes", "ideal_edge_length", "h"};
    spec.content = "sizes";
    spec.naming_hint = "name it 'size'";
    spec.expected_components = "1";
    io::PointArray array = io::read_vtu_point_array(path, wanted, vertices, spec);
    for (std::size_t i = 0; i < vertices; ++i)
        if (!positive_finite(array.values[i]))
            throw IoError(path, 0, "point array '" + array.name + "': value " + num(array.values[i]) + " of vertex " +
                                       std::to_string(i) + " is not a positive finite length");
    return std::move(array.values);
}

std::vector<double> read_text_sizes(const std::string& path, std::size_t vertices) {
    const io::FileText text = io::read_file(path);
    io::Tokenizer tok(path, text.view(), true);
    std::vector<double> v;
    v.reserve(vertices);
    while (tok.skip_space()) {
        const double x = tok.next_double("size value");
        const long line = tok.token_line();
        if (v.size() == vertices)
            throw IoError(path, line, "more values than vertices (expected " + std::to_string(vertices) + ")");
        if (!positive_finite(x)) throw IoError(path, line, "size " + num(x) + " is not a positive finite length");
        if (tok.more_on_line()) throw IoError(path, line, "expected one value per line");
        v.push_back(x);
    }
    if (v.size() != vertices)
        throw IoError(path, tok.line(), "found " + std::to_string(v.size()) + " values, expected " +
                                            std::to_string(vertices) + " (one per vertex)");
    return v;
}


/// a + t (b - a) for lengths a, b > 0 and t in [0, 1], never outside
/// [min(a, b), max(a, b)]: the plain formula cancels to 0 at t = 1 when a
/// is much larger than b (a ramp from 2e37 to 0.05 gave length 0).
double interpolate_lengths(double a, double b, double t) {
    return std::clamp((1.0 - t) * a + t * b, std::min(a, b), std::max(a, b));
}

double median_of(std::vector<double>& x) {
    if (x.empty()) return 0.0;
    const size_t mid = x.size() / 2;
    std::nth_element(x.begin(), x.begin() + mid, x.end());
    double m = x[mid];
    if (x.size() % 2 == 0) m = 0.5 * (m + *std::max_element(x.begin(), x.begin() + mid));
    return m;
}

}  // namespace

void unique_edges(const TetMesh& mesh, std::vector<std::pair<VertexId, VertexId>>& edges) {
    edges.clear();
    edges.reserve(static_cast<size_t>(mesh.num_tets()) * 6);
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        const auto& v = mesh.tet(t);
        for (const auto& e : kEdgeVertex) edges.emplace_back(std::min(v[e[0]], v[e[1]]), std::max(v[e[0]], v[e[1]]));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
}

SizeField SizeField::constant(double length) {
    if (!positive_finite(length)) throw OptionError("ideal edge length must be a positive number, got " + num(length));
    SizeField f;
    f.m_f = [length](const Vec3&) { return length; };
    f.m_constant = true;
    f.m_value = length;
    f.m_description = "constant " + num(length);
    return f;
}

SizeField SizeField::from_function(Function fn, std::string description) {
    if (!fn) throw OptionError("size field callback is empty");
    SizeField f;
    f.m_f = std::move(fn);
    f.m_description = std::move(description);
    return f;
}

SizeField SizeField::linear_ramp(int axis, double from, double to, double length_from, double length_to) {
    if (axis < 0 || axis > 2) throw OptionError("size ramp axis must be x, y or z (0-2), got " + std::to_string(axis));
    if (!std::isfinite(from) || !std::isfinite(to) || from == to)
        throw OptionError("size ramp needs two different finite coordinates, got " + num(from) + " and " + num(to));
    if (!positive_finite(length_from) || !positive_finite(length_to))
        throw OptionError("size ramp lengths must be positive, got " + num(length_from) + " and " + num(length_to));
    SizeField f;
    f.m_f = [=](const Vec3& x) {
        const double t = std::clamp((x[axis] - from) / (to - from), 0.0, 1.0);
        return interpolate_lengths(length_from, length_to, t);
    };
    f.m_description = std::string("ramp ") + "xyz"[axis] + " " + num(length_from) + " at " + num(from) + " to " +
                      num(length_to) + " at " + num(to);
    return f;
}

SizeField SizeField::near_point(const Vec3& center, double length_near, double length_far, double radius) {
    if (!center.allFinite()) throw OptionError("size point center must be finite");
    if (!positive_finite(length_near) || !positive_finite(length_far))
        throw OptionError("size point lengths must be positive, got " + num(length_near) + " and " + num(length_far));
    if (!positive_finite(radius)) throw OptionError("size point radius must be positive, got " + num(radius));
    SizeField f;
    f.m_f = [=](const Vec3& x) {
        const double t = std::min(1.0, (x - center).norm() / radius);
        return interpolate_lengths(length_near, length_far, t);
    };
    f.m_description = "point (" + num(center.x()) + ", " + num(center.y()) + ", " + num(center.z()) + ") " +
                      num(length_near) + " to " + num(length_far) + " within " + num(radius);
    return f;
}

SizeField SizeField::from_vertex_values(const MeshData& mesh, std::vector<double> values) {
    if (values.size() != mesh.points.size())
        throw OptionError("size field has " + std::to_string(values.size()) + " values for " +
                          std::to_string(mesh.points.size()) + " vertices");
    for (size_t i = 0; i < values.size(); ++i)
        if (!positive_finite(values[i]))
            throw OptionError("size of vertex " + std::to_string(i) + " is " + num(values[i]) +
                              ", not a positive finite length");
    for (const TetVertices& t : mesh.tets)
        for (VertexId v : t)
            if (v < 0 || static_cast<size_t>(v) >= mesh.points.size())
                throw OptionError("size field background mesh has a bad vertex index " + std::to_string(v));
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if (!mesh.points[i].allFinite())
            throw OptionError("size field background mesh: vertex " + std::to_string(i) + " has a non-finite coordinate");
    auto interp = std::make_shared<const VertexInterpolator>(mesh, std::move(values));
    SizeField f;
    f.m_f = [interp](const Vec3& x) { return (*interp)(x); };
    f.m_description = "vertex values (" + std::to_string(mesh.points.size()) + " vertices)";
    return f;
}

std::vector<double> read_vertex_sizes(const std::string& path, std::size_t vertices, const std::string& array) {
    if (io::has_vtu_extension(path)) {
        read_mesh(path);  // full validation of the file first (truncation, corrupt data)
        return read_vtu_point_array(path, array, vertices);
    }
    if (!array.empty()) throw IoError(path, 0, "an array name applies to .vtu size files only");
    return read_text_sizes(path, vertices);
}

SizeField load_size_field(const std::string& path, const MeshData& mesh, const std::string& array) {
    if (io::has_vtu_extension(path)) {
        const MeshData background = read_mesh(path);
        std::vector<double> v = read_vtu_point_array(path, array, background.points.size());
        try {
            SizeField f = SizeField::from_vertex_values(background, std::move(v));
            f.set_description("vertex values (" + path + ")");
            return f;
        } catch (const OptionError& e) {
            // The background mesh is the file's (all its tets degenerate, say):
            // a fault of the file, not of the caller's options.
            throw IoError(path, 0, e.what());
        }
    }
    SizeField f = SizeField::from_vertex_values(mesh, read_vertex_sizes(path, mesh.points.size(), array));
    f.set_description("vertex values (" + path + ")");
    return f;
}

double median_edge_length(const TetMesh& mesh, const TensorField& tensor) {
    return summarize_edge_lengths(mesh, {}, 0.5, 1.5, tensor).median_length;
}

EdgeLengthSummary summarize_edge_lengths(const TetMesh& mesh, const SizeField& field, double shortest,
                                         double longest, const TensorField& tensor) {
    EdgeLengthSummary s;
    std::vector<std::pair<VertexId, VertexId>> edges;
    unique_edges(mesh, edges);
    s.edges = static_cast<long>(edges.size());
    if (edges.empty()) return s;
    std::vector<double> len, ratio;
    len.reserve(edges.size());
    if (field) ratio.reserve(edges.size());
    for (const auto& [a, b] : edges) {
        const Vec3 &pa = mesh.point(a), &pb = mesh.point(b);
        const double l = tensor_length(tensor, pa, pb);
        len.push_back(l);
        if (!field) continue;
        const double ideal = field.at_edge(pa, pb);
        if (!positive_finite(ideal)) continue;
        const double r = l / ideal;
        ratio.push_back(r);
        if (r < shortest) ++s.too_short;
        else if (r > longest) ++s.too_long;
    }
    const auto [mn, mx] = std::minmax_element(len.begin(), len.end());
    s.min_length = *mn;
    s.max_length = *mx;
    s.median_length = median_of(len);
    if (!ratio.empty()) {
        const auto [rn, rx] = std::minmax_element(ratio.begin(), ratio.end());
        s.min_ratio = *rn;
        s.max_ratio = *rx;
        s.median_ratio = median_of(ratio);
    }
    s.fraction_in_range = static_cast<double>(s.edges - s.too_short - s.too_long) / static_cast<double>(s.edges);
    return s;
}

}  // namespace remesh

// Applying transfer maps to user arrays (dynamic.hpp): new_r = Σ w_rs old_s.
#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>

#include <string>

namespace remesh {

namespace {

template <class T, class Zero>
std::vector<T> apply(const std::vector<std::int32_t>& offsets, const std::vector<std::int32_t>& sources,
                     const std::vector<double>& weights, const std::vector<T>& old_values, std::size_t old_count,
                     int components, Zero zero, const char* what) {
    if (components < 1) throw OptionError(std::string(what) + ": components must be >= 1");
    if (old_values.size() != old_count * static_cast<std::size_t>(components))
        throw OptionError(std::string(what) + ": expected " + std::to_string(old_count * components) +
                          " old values (" + std::to_string(old_count) + " × " + std::to_string(components) +
                          "), got " + std::to_string(old_values.size()));
    if (offsets.empty()) return {};
    const std::size_t rows = offsets.size() - 1;
    std::vector<T> out(rows * components, zero);
    for (std::size_t r = 0; r < rows; ++r)
        for (std::int32_t e = offsets[r]; e < offsets[r + 1]; ++e)
            for (int c = 0; c < components; ++c)
                out[r * components + c] += weights[e] * old_values[static_cast<std::size_t>(sources[e]) * components + c];
    return out;
}

}  // namespace

std::vector<double> transfer_tet_field(const TransferMaps& m, const std::vector<double>& old_values, int components) {
    return apply(m.tet_offsets, m.tet_sources, m.tet_weights, old_values, m.old_tets, components, 0.0,
                 "transfer_tet_field");
}
std::vector<double> transfer_vertex_field(const TransferMaps& m, const std::vector<double>& old_values, int components) {
    return apply(m.vertex_offsets, m.vertex_sources, m.vertex_weights, old_values, m.old_vertices, components, 0.0,
                 "transfer_vertex_field");
}
std::vector<Vec3> transfer_tet_field(const TransferMaps& m, const std::vector<Vec3>& old_values) {
    return apply(m.tet_offsets, m.tet_sources, m.tet_weights, old_values, m.old_tets, 1, Vec3(Vec3::Zero()),
                 "transfer_tet_field");
}
std::vector<Vec3> transfer_vertex_field(const TransferMaps& m, const std::vector<Vec3>& old_values) {
    return apply(m.vertex_offsets, m.vertex_sources, m.vertex_weights, old_values, m.old_vertices, 1,
                 Vec3(Vec3::Zero()), "transfer_vertex_field");
}
std::vector<Mat3> transfer_tet_field(const TransferMaps& m, const std::vector<Mat3>& old_values) {
    return apply(m.tet_offsets, m.tet_sources, m.tet_weights, old_values, m.old_tets, 1, Mat3(Mat3::Zero()),
                 "transfer_tet_field");
}
std::vector<Mat3> transfer_vertex_field(const TransferMaps& m, const std::vector<Mat3>& old_values) {
    return apply(m.vertex_offsets, m.vertex_sources, m.vertex_weights, old_values, m.old_vertices, 1,
                 Mat3(Mat3::Zero()), "transfer_vertex_field");
}

}  // namespace remesh

#include "io/vtk_cells.hpp"

#include "io/text_input.hpp"

#include <remesh/error.hpp>

namespace remesh::io {

namespace {

struct TypeName {
    int type;
    const char* name;
};

constexpr TypeName kTypeNames[] = {
    {1, "vertex"},
    {2, "poly_vertex"},
    {3, "line"},
    {4, "poly_line"},
    {5, "triangle"},
    {6, "triangle_strip"},
    {7, "polygon"},
    {8, "pixel"},
    {9, "quad"},
    {10, "tetra"},
    {11, "voxel"},
    {12, "hexahedron"},
    {13, "wedge"},
    {14, "pyramid"},
    {15, "pentagonal_prism"},
    {16, "hexagonal_prism"},
    {21, "quadratic_edge"},
    {22, "quadratic_triangle"},
    {23, "quadratic_quad"},
    {24, "quadratic_tetra"},
    {25, "quadratic_hexahedron"},
    {42, "polyhedron"},
};

/// Nodes of the cell types that are accepted, 0 for the others.
int accepted_nodes(int type) {
    switch (type) {
        case kVtkTriangle:
            return 3;
        case kVtkTetra:
            return 4;
        case kVtkQuadraticTetra:
            return 10;
        default:
            return 0;
    }
}

struct CellContext {
    const std::string& path;
    const VtkCells& cells;
    long line(std::size_t c) const { return cells.cell_lines.empty() ? 0 : cells.cell_lines[c]; }
    [[noreturn]] void fail(std::size_t c, const std::string& message) const {
        throw IoError(path, line(c), "cell " + std::to_string(c) + ": " + message);
    }
};

/// Checked point ids of cell c (first `keep` of them).
template <std::size_t N>
std::array<VertexId, N> cell_vertices(const CellContext& ctx, std::size_t c) {
    const auto& cells = ctx.cells;
    const std::int64_t begin = cells.offsets[c], end = cells.offsets[c + 1];
    const int type = cells.types[c];
    const int nodes = accepted_nodes(type);
    if (end - begin != nodes) {
        ctx.fail(c, vtk_type_name(type) + " with " + std::to_string(end - begin) + " points (expected " +
                        std::to_string(nodes) + ")");
    }
    const auto np = static_cast<std::int64_t>(cells.points.size());
    for (std::int64_t k = begin; k < end; ++k) {
        const std::int64_t v = cells.connectivity[static_cast<std::size_t>(k)];
        if (v < 0 || v >= np) {
            ctx.fail(c, "point id " + std::to_string(v) + " out of range [0, " + std::to_string(np - 1) + "]");
        }
    }
    std::array<VertexId, N> out{};
    for (std::size_t j = 0; j < N; ++j)
        out[j] = static_cast<VertexId>(cells.connectivity[static_cast<std::size_t>(begin) + j]);
    for (std::size_t a = 0; a < N; ++a)
        for (std::size_t b = a + 1; b < N; ++b)
            if (out[a] == out[b]) ctx.fail(c, vtk_type_name(type) + " with a repeated vertex");
    return out;
}

void check_arrays(const std::string& path, const VtkCells& cells) {
    const std::size_t n = cells.types.size();
    if (cells.offsets.size() != n + 1 || cells.offsets.front() != 0 ||
        cells.offsets.back() != static_cast<std::int64_t>(cells.connectivity.size())) {
        throw IoError(path, 0, "inconsistent cell offsets and connectivity");
    }
    for (std::size_t c = 0; c < n; ++c) {
        if (cells.offsets[c + 1] < cells.offsets[c]) throw IoError(path, 0, "decreasing cell offsets");
    }
    if (!cells.labels.empty() && cells.labels.size() != n)
        throw IoError(path, 0, "cell label array has the wrong size");
    if (!cells.markers.empty() && cells.markers.size() != n)
        throw IoError(path, 0, "cell marker array has the wrong size");
    if (!cells.point_markers.empty() && cells.point_markers.size() != cells.points.size()) {
        throw IoError(path, 0, "point marker array has the wrong size");
    }
}

}  // namespace

bool is_label_name(std::string_view name) { return name == "label" || name == "region"; }
bool is_marker_name(std::string_view name) { return name == "marker" || name == "boundary_marker"; }
bool is_point_marker_name(std::string_view name) { return name == "point_marker" || name == "marker"; }

std::string vtk_type_name(int type) {
    for (const auto& t : kTypeNames)
        if (t.type == type) return t.name;
    return "unknown";
}

MeshData vtk_to_mesh(const std::string& path, VtkCells cells) {
    check_arrays(path, cells);
    if (cells.points.size() > 2147483647u) throw IoError(path, 0, "too many points for 32-bit vertex ids");
    const CellContext ctx{path, cells};
    MeshData data;
    data.tets.reserve(cells.types.size());
    if (!cells.labels.empty()) data.tet_labels.reserve(cells.types.size());
    for (std::size_t c = 0; c < cells.types.size(); ++c) {
        const int type = cells.types[c];
        if (type == kVtkTetra || type == kVtkQuadraticTetra) {
            data.tets.push_back(cell_vertices<4>(ctx, c));
            if (!cells.labels.empty()) data.tet_labels.push_back(cells.labels[c]);
        } else if (type == kVtkTriangle) {
            MarkedFace f;
            f.v = cell_vertices<3>(ctx, c);
            // Without a marker array a triangle carries no information.
            if (cells.markers.empty()) continue;
            f.marker = cells.markers[c];
            data.faces.push_back(f);
        } else {
            ctx.fail(c, "unsupported cell type " + std::to_string(type) + " (" + vtk_type_name(type) +
                            "); only tetra and triangle cells are accepted");
        }
    }
    data.points = std::move(cells.points);
    data.point_markers = std::move(cells.point_markers);
    if (data.points.empty()) throw IoError(path, 0, "the mesh has no points");
    if (data.tets.empty()) throw IoError(path, 0, "the mesh has no tetrahedra");
    return data;
}

}  // namespace remesh::io

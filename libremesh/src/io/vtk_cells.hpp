#pragma once
/// @file vtk_cells.hpp
/// @brief Private: the unstructured-grid arrays shared by the .vtu and .vtk
/// readers and writers, and their conversion from/to MeshData.

#include <remesh/mesh_data.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace remesh::io {

/// VTK cell type ids used here.
inline constexpr int kVtkTriangle = 5;
inline constexpr int kVtkTetra = 10;
inline constexpr int kVtkQuadraticTetra = 24;

/// @brief A VTK unstructured grid as plain arrays.
struct VtkCells {
    std::vector<Vec3> points;
    std::vector<std::uint8_t> types;         ///< per cell
    std::vector<std::int64_t> offsets{0};    ///< per cell + 1, offsets[0] == 0
    std::vector<std::int64_t> connectivity;  ///< point ids
    std::vector<long> cell_lines;            ///< source line per cell, or empty
    std::vector<int> labels;                 ///< per cell ("label"/"region"), or empty
    std::vector<int> markers;                ///< per cell ("marker"/"boundary_marker"), or empty
    std::vector<int> point_markers;          ///< per point ("point_marker"/"marker"), or empty
};

/// @brief Which known array a cell-data array name denotes.
bool is_label_name(std::string_view name);
bool is_marker_name(std::string_view name);
bool is_point_marker_name(std::string_view name);

/// @brief Human-readable VTK cell type name ("hexahedron", or "unknown").
std::string vtk_type_name(int type);

/// @brief Converts to MeshData: tetra (and quadratic tetra, first 4 nodes)
/// cells become tets, triangle cells become faces if a marker array exists
/// (they are checked but dropped otherwise).
/// @throws IoError(path, line, ...) on other cell types, bad point ids, a
///         repeated vertex or an empty mesh (line from cell_lines or 0).
MeshData vtk_to_mesh(const std::string& path, VtkCells cells);

}  // namespace remesh::io

#pragma once
/// @file formats.hpp
/// @brief Private per-format readers and writers behind remesh/mesh_io.hpp.

#include <remesh/mesh_data.hpp>
#include <remesh/mesh_io.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace remesh::io {

/// @brief Reads base.node, base.ele and (if present) base.face.
MeshData read_tetgen(const std::string& base);
/// @brief read_tetgen on file contents already in memory (no file access;
/// the fuzz targets' entry point); errors name base.node etc. as the files.
MeshData read_tetgen_text(const std::string& base, std::string_view node, std::string_view ele,
                          const std::string_view* face);
/// @brief Writes base.node, base.ele and (if faces) base.face, atomically as a set.
void write_tetgen(const std::string& base, const MeshData& data);

/// @brief Reads a Medit ASCII .mesh file.
MeshData read_medit(const std::string& path);
/// @brief read_medit on the file's contents in memory; `path` names it in errors.
MeshData read_medit_text(const std::string& path, std::string_view text);
/// @brief Writes a Medit ASCII .mesh file.
void write_medit(const std::string& path, const MeshData& data);

/// @brief Reads a VTK XML unstructured grid.
MeshData read_vtu(const std::string& path);
/// @brief Writes a VTK XML unstructured grid (binary appended, uncompressed).
void write_vtu_file(const std::string& path, const MeshData& data, const std::vector<NamedArray>& cell_data,
                    const std::vector<NamedArray>& point_data);

/// @brief Reads a legacy VTK unstructured grid (ASCII parsed here, BINARY via VTK).
MeshData read_vtk_legacy(const std::string& path);
/// @brief read_vtk_legacy on the file's contents in memory; `path` names it in errors.
MeshData read_vtk_legacy_text(const std::string& path, std::string_view text);
/// @brief Writes a legacy VTK ASCII unstructured grid.
void write_vtk_legacy(const std::string& path, const MeshData& data);

/// @brief Checks what every writer needs: non-empty mesh, indices in range,
/// finite coordinates, no tet with a repeated vertex, consistent array sizes.
/// @throws IoError(path, 0, ...) naming the first problem.
void check_for_write(const std::string& path, const MeshData& data);

}  // namespace remesh::io

#pragma once
/// @file mesh_io.hpp
/// @brief Reading and writing tetrahedral meshes: TetGen (.node/.ele/.face),
/// Medit ASCII (.mesh), VTK XML (.vtu) and legacy VTK (.vtk).
///
/// Every reader produces 0-based MeshData. Every malformed input throws
/// IoError naming the file and the 1-based line of the offending token (0 when
/// no line applies, e.g. inside a VTU file). Every write is atomic: the data go
/// to temporary files next to the targets, which are renamed over the targets
/// only once everything has been written; on failure the temporaries are
/// removed and existing outputs are left untouched.

#include <remesh/export.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/tet_mesh.hpp>

#include <string>
#include <vector>

namespace remesh {

/// @brief The file formats understood by read_mesh / write_mesh.
enum class MeshFormat {
    tetgen,      ///< base.node + base.ele (+ base.face); path is the base or a .node/.ele/.face file
    medit,       ///< Medit ASCII .mesh
    vtu,         ///< VTK XML unstructured grid .vtu
    vtk_legacy,  ///< legacy VTK .vtk (unstructured grid)
};

/// @brief A named per-cell or per-point array for write_vtu (e.g. simulation
/// fields). `values` holds `components` values per tuple, tuple-major.
struct NamedArray {
    std::string name;
    int components = 1;
    std::vector<double> values;
};

/// @brief Format implied by the extension of `path`: .node/.ele/.face or no
/// extension -> tetgen (base name), .mesh -> medit, .vtu -> vtu, .vtk -> vtk_legacy.
/// @throws IoError on any other extension.
REMESH_API MeshFormat mesh_format(const std::string& path);

/// @brief Reads a mesh; the format follows from the extension (see mesh_format;
/// a path with an unknown extension is also read as a TetGen base name if
/// path + ".node" exists).
///
/// TetGen: reads base.node and base.ele, and base.face when present (boundary
/// markers). 0- or 1-based numbering follows the first index in .node. The
/// first .ele attribute becomes tet_labels, .node boundary markers become
/// point_markers. Medit: vertex refs -> point_markers, tetrahedron refs ->
/// tet_labels, Triangles -> faces; other blocks (Edges, Corners, ...) are
/// skipped. VTK: tetra cells (quadratic tetra: first 4 nodes) -> tets, cell
/// array "label"/"region" -> tet_labels, triangle cells -> faces when a cell
/// array "marker"/"boundary_marker" exists (ignored otherwise), point array
/// "point_marker"/"marker" -> point_markers; any other cell type is an error.
/// @throws IoError on a missing, unreadable or malformed file, an empty mesh or
///         a tetrahedron with a repeated vertex.
REMESH_API MeshData read_mesh(const std::string& path);

/// @brief Writes a mesh atomically; the format follows from the extension (see
/// mesh_format). TetGen writes base.node + base.ele (+ base.face when faces is
/// non-empty), 0-based. Doubles are written so that they read back bit-exactly.
/// @throws IoError if the data are inconsistent (bad index, array size,
///         non-finite coordinate, empty mesh) or the files cannot be written.
REMESH_API void write_mesh(const std::string& path, const MeshData& data);

/// @brief Writes a VTU file (binary appended, uncompressed) with extra cell
/// and point arrays. Tets come first, then the faces as triangle cells. A
/// cell array holds components values per tet (face cells get 0) or per cell
/// (tets then faces); a point array holds components values per point.
/// @throws IoError as write_mesh, or if an array has the wrong size.
REMESH_API void write_vtu(const std::string& path, const MeshData& data, const std::vector<NamedArray>& cell_data,
               const std::vector<NamedArray>& point_data);

/// @brief read_mesh followed by TetMesh::from_data (with @p threads, see
/// parallel.hpp: 0 = OpenMP's default; the mesh does not depend on it).
/// @throws IoError from read_mesh, or IoError(path, 0, message) when the mesh is
///         not a valid tetrahedral mesh (InvalidMeshError).
REMESH_API TetMesh load_mesh(const std::string& path, BuildReport* report = nullptr, int threads = 0);

}  // namespace remesh

#pragma once
/// @file mesh_data.hpp
/// @brief Plain-array mesh exchange format: what readers produce, writers
/// consume, and TetMesh is built from / compacted to.

#include <remesh/types.hpp>

#include <string>
#include <vector>

namespace remesh {

/// A marked boundary (or interface) triangle, as read from .face / Medit
/// Triangles / a VTK triangle cell with a marker array.
struct MarkedFace {
    std::array<VertexId, 3> v{};
    int marker = 0;
};

/// A tetrahedral mesh as flat arrays with 0-based indices.
struct MeshData {
    std::vector<Vec3> points;           ///< (#V) vertex coordinates
    std::vector<TetVertices> tets;      ///< (#T) vertex ids, any orientation on input
    std::vector<int> tet_labels;        ///< (#T) region label per tet, or empty
    std::vector<int> point_markers;     ///< (#V) point marker, or empty
    std::vector<MarkedFace> faces;      ///< marked triangles (boundary markers), may be empty
};

/// Diagnostics gathered while building a TetMesh from MeshData.
struct BuildReport {
    long reoriented_tets = 0;   ///< tets listed with negative orientation, flipped
    long isolated_vertices = 0; ///< vertices used by no tet (kept, never touched)
    long ignored_faces = 0;     ///< marked faces that are not faces of the mesh
};

}  // namespace remesh

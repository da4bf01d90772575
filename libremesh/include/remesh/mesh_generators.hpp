#pragma once
/// @file mesh_generators.hpp
/// @brief Structured tet meshes: the Kuhn triangulation of a grid, for tests,
/// benchmarks and simple scenes (a box, a bar, a mapped grid).

#include <remesh/export.hpp>
#include <remesh/mesh_data.hpp>

#include <array>
#include <functional>

namespace remesh {

/// @brief Kuhn triangulation of a grid of cells[0] × cells[1] × cells[2]
/// cells: every cell split into the 6 tets along the paths from its corner
/// (i, j, k) to (i+1, j+1, k+1), conforming between neighbouring cells.
/// Grid vertex (i, j, k) is point (k·(ny+1) + j)·(nx+1) + i, placed at
/// position(i, j, k); each tet is oriented positively by the exact
/// predicate.
/// @throws OptionError if a cell count is below 1.
/// @throws InvalidMeshError naming the cell if position() makes a tet
///         degenerate (zero volume).
REMESH_API MeshData kuhn_grid_mesh(const std::array<int, 3>& cells, const std::function<Vec3(int i, int j, int k)>& position);

/// @brief kuhn_grid_mesh of the box [lo, hi] with evenly spaced grid points
/// (point (i, j, k) at lo + (hi − lo)·(i, j, k)/cells).
/// @throws OptionError if a cell count is below 1 or the box is empty.
REMESH_API MeshData box_mesh(const std::array<int, 3>& cells, const Vec3& lo = Vec3::Zero(), const Vec3& hi = Vec3::Ones());

}  // namespace remesh

#pragma once
// Shared helpers for the test suite: data paths and small hand-built meshes.
#include <remesh/tet_mesh.hpp>

#include <string>
#include <vector>

namespace remesh::test {

/// tests/data/<name>
std::string data_path(const std::string& name);
/// ../shared/meshes/<name> (may not exist in a plain clone).
std::string shared_mesh_path(const std::string& name);
/// True if ../shared/meshes exists (extended tests run only then).
bool have_shared_meshes();
/// Names (without extension) of the corpus meshes in tests/data.
std::vector<std::string> small_corpus();

/// Sum of the signed volumes of the alive tets.
double mesh_volume(const TetMesh& mesh);
/// Handles of the alive tets, ascending.
std::vector<TetId> alive_tets(const TetMesh& mesh);

/// A mesh of the unit cube split into 6 tets (Kuhn triangulation) per cell,
/// n x n x n cells; all tets positive.
MeshData kuhn_cube(int n);
/// kuhn_cube(n) with every interior vertex moved by a (deterministic, from
/// `seed`) random offset of up to 0.15/n per coordinate: no tet inverts.
MeshData jittered_kuhn_cube(int n, unsigned seed);
/// kuhn_cube(n) stretched to a 3 x 1 x 1 bar along x (the dynamic tests' bar).
MeshData kuhn_bar(int n);
/// Rotation of `rest` about the bar's axis (y = z = 0.5) by `degrees` × w,
/// w growing linearly from 0 at x <= x_fixed to 1 at x = 3.
Vec3 twisted_bar_point(const Vec3& rest, double degrees, double x_fixed);

}  // namespace remesh::test

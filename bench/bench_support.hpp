#pragma once
// Inputs shared by the benchmarks.
#include <remesh/mesh_data.hpp>

#include <string>

namespace remesh::bench {

/// Kuhn triangulation of the unit cube, n^3 cells, 6 n^3 tets, with every
/// interior vertex jittered by up to `jitter` cell widths (deterministic).
MeshData jittered_cube(int n, double jitter = 0.2);

/// ../shared/meshes/<name> if it exists, else "".
std::string shared_mesh(const std::string& name);

/// The three load averages of /proc/loadavg ("1.00 0.80 0.50").
std::string load_average();

/// The value after option argv[i] (advancing i); exits with status 2 and a
/// message if there is none.
const char* option_value(int argc, char** argv, int& i);

}  // namespace remesh::bench

#pragma once
/// @file mesh_check.hpp
/// @brief Consistency checker: conformity, orientation, adjacency, manifold
/// boundary, vertex-to-tet pointers and free lists. Used by the tests after
/// every operation and behind the `--check` debug option.

#include <remesh/export.hpp>
#include <remesh/tet_mesh.hpp>

#include <string>
#include <vector>

namespace remesh {

struct CheckReport {
    std::vector<std::string> problems;  ///< one line per problem, naming elements
    bool ok() const { return problems.empty(); }
    /// All problems joined by newlines.
    std::string to_string() const;
};

/// Checks every invariant of the mesh; O(#T log #T). Stops collecting after
/// `max_problems` problems.
REMESH_API CheckReport check_mesh(const TetMesh& mesh, int max_problems = 20);

}  // namespace remesh

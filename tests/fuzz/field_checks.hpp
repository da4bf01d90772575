#pragma once
// What the field targets require of a field the library accepted: finite
// positive lengths and symmetric positive definite tensors wherever the
// library evaluates them (vertices, edge midpoints, barycenters of the
// mesh they are used on).
#include <remesh/mesh_data.hpp>
#include <remesh/size_field.hpp>
#include <remesh/tensor_field.hpp>

namespace remesh::fuzz {

/// The mesh the fields are evaluated on: the unit cube as 6 Kuhn tets
/// (8 vertices, so a per-vertex text file needs 8 lines).
const MeshData& probe_mesh();

/// Aborts (a finding) unless ℓ is finite and positive at every probe point.
void check_size_field(const SizeField& field, const MeshData& mesh);

/// Aborts (a finding) unless E is finite, symmetric and positive definite at
/// every probe point.
void check_tensor_field(const TensorField& field, const MeshData& mesh);

}  // namespace remesh::fuzz

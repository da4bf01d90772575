#pragma once
// What layers above the schedule may add to a static run (internal header):
// an extra invariant every operation of the run must keep. The distributed
// driver freezes the faces a part shares with its neighbours this way
// (distributed/frozen_interface.hpp); the public improve_mesh runs with none.
#include <remesh/improve.hpp>

#include <functional>
#include <vector>

namespace remesh {

/// OpContext::accept: called on the tets an operation created, after it was
/// applied; false rolls the operation back. Called from the speculative
/// rounds' threads too, so it must only read the mesh.
using OperationFilter = std::function<bool(const TetMesh&, const std::vector<TetId>& created)>;

/// improve_mesh with every operation (nested ones included) also checked by
/// `accept` (none if empty).
ImproveResult improve_mesh_filtered(TetMesh& mesh, const ImproveOptions& options, const OperationFilter& accept,
                                    const Logger& logger = {}, const ProgressCallback& progress = {});

}  // namespace remesh

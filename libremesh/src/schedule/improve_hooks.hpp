#pragma once
// What layers above the schedule may add to a static run (internal header):
// an extra invariant every operation of the run must keep, and tets its angle
// goal does not ask about. The distributed driver freezes the faces a part
// shares with its neighbours this way (distributed/frozen_interface.hpp) and
// exempts the tets at them from the goal; the public improve_mesh runs with
// neither.
#include <remesh/improve.hpp>

#include <functional>
#include <vector>

namespace remesh {

/// OpContext::accept: called on the tets an operation created, after it was
/// applied; false rolls the operation back. Called from the speculative
/// rounds' threads too, so it must only read the mesh.
using OperationFilter = std::function<bool(const TetMesh&, const std::vector<TetId>& created)>;

/// True for a tet the run's angle goal does not ask about (min_angle_goal,
/// max_angle_goal): the goal is met when every other tet meets it, and the
/// goal-focused passes leave such tets out. A distributed part's tets at its
/// frozen interface: the next round improves them inside a part.
using GoalExemption = std::function<bool(const TetMesh&, TetId)>;

struct ImproveHooks {
    OperationFilter accept;  ///< none if empty
    GoalExemption exempt_from_goal;  ///< none if empty
};

/// improve_mesh with the hooks: every operation (nested ones included) also
/// checked by `accept`; with an angle goal, the goal and the passes'
/// progress are judged without the exempt tets (they are still worked on).
ImproveResult improve_mesh_filtered(TetMesh& mesh, const ImproveOptions& options, const ImproveHooks& hooks,
                                    const Logger& logger = {}, const ProgressCallback& progress = {});

}  // namespace remesh

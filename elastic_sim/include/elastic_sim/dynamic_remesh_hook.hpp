#pragma once
/// @file dynamic_remesh_hook.hpp
/// @brief The RemeshHook that couples the simulation to libremesh's step API
/// (remesh::DynamicMesher): after every step the current world positions and
/// the prescribed (fixed) vertices go in; the new mesh and the transfer maps
/// come out. This is the reference client of the step API.

#include <elastic_sim/remesh_hook.hpp>

#include <remesh/dynamic.hpp>

#include <memory>

namespace elastic_sim {

class DynamicRemeshHook final : public RemeshHook {
public:
    /// @param options bounds, schedule (dynamic or static_until_bounds), boundary mode.
    explicit DynamicRemeshHook(remesh::DynamicOptions options);
    std::optional<RemeshUpdate> after_step(const SimState& state) override;
    /// Stats of the last call (step index, bad tets, remeshed volume, time).
    const remesh::StepStats& last_stats() const { return m_last; }

private:
    remesh::DynamicOptions m_options;
    std::unique_ptr<remesh::DynamicMesher> m_mesher;
    remesh::StepStats m_last;
};

}  // namespace elastic_sim

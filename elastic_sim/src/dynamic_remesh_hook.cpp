// DynamicRemeshHook: the simulation's view of remesh::DynamicMesher.
#include <elastic_sim/dynamic_remesh_hook.hpp>
#include <elastic_sim/simulation.hpp>

#include <string>

namespace elastic_sim {

DynamicRemeshHook::DynamicRemeshHook(remesh::DynamicOptions options) : m_options(std::move(options)) {}

std::optional<RemeshUpdate> DynamicRemeshHook::after_step(const SimState& state) {
    const int n = state.num_vertices();
    // The mesher is built on the first call from the simulation's own mesh, so
    // both number vertices and tets the same way; after every update the
    // simulation adopts the mesher's numbering (apply_remesh), keeping them in step.
    if (!m_mesher) m_mesher = std::make_unique<remesh::DynamicMesher>(state.mesh.to_data(), m_options);
    if (static_cast<int>(m_mesher->mesh().points.size()) != n)
        throw SimulationError("dynamic remesh: the simulation and the mesher disagree on the vertex count");
    std::vector<remesh::Vec3> positions(n);
    std::vector<std::uint8_t> fixed(n);
    for (int i = 0; i < n; ++i) {
        positions[i] = state.position(i);
        fixed[i] = state.mesh.vertex_data(i).fixed ? 1 : 0;  // prescribed this step (sync_mesh)
    }
    m_mesher->set_fixed(fixed);
    remesh::StepResult r = m_mesher->step(positions);
    m_last = r.stats;
    // The simulation's positions hold no inverted tet (Newton's line search);
    // the mesher's sub-steps toward them can still end at their cap with some.
    // A state on such a mesh would be wrong, so the run stops here, saying so.
    if (r.status == remesh::StepStatus::inverted_input)
        throw SimulationError("dynamic remesh: the repair left " + std::to_string(r.stats.inverted_after) +
                              " inverted tets after " + std::to_string(r.stats.substeps) +
                              " sub-steps (max_substeps reached)");
    if (r.transfer.identity) return std::nullopt;
    RemeshUpdate up;
    up.mesh = std::move(r.mesh);
    const remesh::TransferMaps& T = r.transfer;
    for (size_t j = 0; j + 1 < T.vertex_offsets.size(); ++j)
        for (int e = T.vertex_offsets[j]; e < T.vertex_offsets[j + 1]; ++e)
            up.transfer.vertex_weights.emplace_back(static_cast<int>(j), T.vertex_sources[e], T.vertex_weights[e]);
    for (size_t j = 0; j + 1 < T.tet_offsets.size(); ++j)
        for (int e = T.tet_offsets[j]; e < T.tet_offsets[j + 1]; ++e)
            up.transfer.tet_weights.emplace_back(static_cast<int>(j), T.tet_sources[e], T.tet_weights[e]);
    up.changed_tets = std::move(r.changed_tets);
    up.remeshed_volume = r.stats.remeshed_volume * r.stats.domain_volume;
    up.seconds = r.stats.seconds;
    return up;
}

}  // namespace elastic_sim

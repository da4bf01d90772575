// EdgeContractPass, Listing 4.3.
#include "passes/contraction_pass.hpp"

#include "core/parallel_util.hpp"
#include "passes/speculative_rounds.hpp"

#include <algorithm>

namespace remesh {

std::vector<TetId> edge_contraction_pass(TetMesh& mesh, const std::vector<TetId>& K, const ContractionOptions& opt,
                                         const OpContext& ctx, SpeculativeRounds* spec) {
    std::vector<std::pair<VertexId, VertexId>> edges;
    for (TetId t : K) {
        if (!mesh.tet_alive(t)) continue;
        const auto& v = mesh.tet(t);
        for (const auto& e : kEdgeVertex) edges.emplace_back(std::min(v[e[0]], v[e[1]]), std::max(v[e[0]], v[e[1]]));
    }
    // Pairs of ints: par::sort gives std::sort's result on all threads.
    const int nt = resolve_threads(ctx.threads);
    par::sort(edges, std::less<>(), nt);
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<TetId> result(K.begin(), K.end());
    auto op = [&](TetMesh& m, long i, const OpContext& c) {
        const auto [a, b] = edges[static_cast<std::size_t>(i)];
        if (!m.vertex_alive(a) || !m.vertex_alive(b)) return OpOutcome{};
        return contract_edge(m, a, b, opt, c);
    };
    auto region = [&](const TetMesh&, long i, std::vector<VertexId>& r) {
        r.push_back(edges[static_cast<std::size_t>(i)].first);
        r.push_back(edges[static_cast<std::size_t>(i)].second);
    };
    run_operations(mesh, static_cast<long>(edges.size()), ctx, spec, op, region,
                   [&](const OpOutcome& o) { result.insert(result.end(), o.created.begin(), o.created.end()); });
    // K': surviving tets (handles may have been reused by created ones; dedupe).
    par::sort(result, std::less<>(), nt);
    result.erase(std::unique(result.begin(), result.end()), result.end());
    result.erase(std::remove_if(result.begin(), result.end(), [&](TetId t) { return !mesh.tet_alive(t); }),
                 result.end());
    return result;
}

}  // namespace remesh

// PT-Scotch on the dual graph of the tets (partition.hpp).
#include "distributed/mpi/partition.hpp"

#include <cstdio>
#include <stdint.h>
#include <ptscotch.h>

#include <algorithm>
#include <tuple>

namespace remesh::mpi {

namespace {

// The graph in PT-Scotch's distributed CSR arrays (global vertex numbers,
// base 0); it must outlive the SCOTCH_Dgraph that points into it.
struct DualGraph {
    std::vector<SCOTCH_Num> vert, edge, weight;
};

DualGraph dual_graph(const FaceLinks& links, std::size_t tets, const std::vector<std::uint8_t>& band, int heavy) {
    DualGraph g;
    const auto edges = static_cast<std::size_t>(
        std::count_if(links.neighbor.begin(), links.neighbor.begin() + static_cast<std::ptrdiff_t>(4 * tets),
                      [](long long n) { return n >= 0; }));
    g.vert.reserve(tets + 1);
    g.edge.reserve(edges);  // exactly: no growth slack at the peak
    g.weight.reserve(edges);
    g.vert.push_back(0);
    for (std::size_t t = 0; t < tets; ++t) {
        for (std::size_t s = 4 * t; s < 4 * t + 4; ++s) {
            if (links.neighbor[s] < 0) continue;
            g.edge.push_back(static_cast<SCOTCH_Num>(links.neighbor[s]));
            const bool in_band = (!band.empty() && band[t]) || links.neighbor_flag[s];
            g.weight.push_back(in_band ? heavy : 1);
        }
        g.vert.push_back(static_cast<SCOTCH_Num>(g.edge.size()));
    }
    return g;
}

}  // namespace

std::vector<int> partition_tets(const Comm& c, FaceLinks links, std::size_t tets,
                                const std::vector<std::uint8_t>& band, int heavy, double imbalance,
                                std::string* problem) {
    std::vector<int> parts(tets, 0);
    if (c.size == 1) return parts;
    DualGraph g = dual_graph(links, tets, band, heavy);
    links = FaceLinks{};  // 52 bytes per tet, not needed by PT-Scotch
    // Without a band (the first partition) every edge weighs 1: PT-Scotch's
    // default, and no copy of the weights inside it.
    const bool unit = std::all_of(g.weight.begin(), g.weight.end(), [](SCOTCH_Num w) { return w == 1; });
    if (unit) g.weight = {};
    std::vector<SCOTCH_Num> result(std::max<std::size_t>(tets, 1), 0);
    // A context of one thread with a fixed seed: PT-Scotch otherwise seeds
    // its generator from the clock and partitions differently every run...
    SCOTCH_Context context;
    SCOTCH_Dgraph graph, bound;
    SCOTCH_Strat strat;
    SCOTCH_stratInit(&strat);
    int rc = SCOTCH_contextInit(&context);
    if (rc == 0) rc = SCOTCH_contextOptionSetNum(&context, SCOTCH_OPTIONNUMDETERMINISTIC, 1);
    if (rc == 0) rc = SCOTCH_contextOptionSetNum(&context, SCOTCH_OPTIONNUMRANDOMFIXEDSEED, 1);
    if (rc == 0) rc = SCOTCH_contextThreadSpawn(&context, 1, nullptr);
    // ... and the generator back at its seed: an earlier call in this
    // process must not change the parts.
    SCOTCH_randomReset();
    if (rc == 0) SCOTCH_contextRandomReset(&context);
    if (rc == 0) rc = SCOTCH_dgraphInit(&graph, c.comm);
    if (rc == 0) {
        const auto n = static_cast<SCOTCH_Num>(tets);
        const auto m = static_cast<SCOTCH_Num>(g.edge.size());
        rc = SCOTCH_dgraphBuild(&graph, 0, n, n, g.vert.data(), g.vert.data() + 1, nullptr, nullptr, m, m,
                                g.edge.data(), nullptr, unit ? nullptr : g.weight.data());
        if (rc == 0) rc = SCOTCH_dgraphInit(&bound, c.comm);
        if (rc == 0) rc = SCOTCH_contextBindDgraph(&context, &graph, &bound);
        if (rc == 0) rc = SCOTCH_stratDgraphMapBuild(&strat, SCOTCH_STRATQUALITY, c.size, c.size, imbalance);
        if (rc == 0) rc = SCOTCH_dgraphPart(&bound, c.size, &strat, result.data());
        SCOTCH_dgraphExit(&bound);
        SCOTCH_dgraphExit(&graph);
    }
    SCOTCH_stratExit(&strat);
    SCOTCH_contextExit(&context);
    if (rc != 0 && problem && problem->empty()) *problem = "PT-Scotch could not partition the dual graph (code " + std::to_string(rc) + ")";
    for (std::size_t t = 0; t < tets; ++t) parts[t] = static_cast<int>(result[t]);
    return parts;
}

std::vector<int> parts_to_ranks(const Comm& c, const std::vector<int>& part) {
    const auto n = static_cast<std::size_t>(c.size);
    std::vector<long long> count(n * n, 0), total(n * n, 0);  // [part * n + rank]
    for (int p : part) ++count[static_cast<std::size_t>(p) * n + static_cast<std::size_t>(c.rank)];
    MPI_Allreduce(count.data(), total.data(), static_cast<int>(n * n), MPI_LONG_LONG, MPI_SUM, c.comm);
    std::vector<std::tuple<long long, int, int>> order;  // (-count, part, rank)
    for (std::size_t p = 0; p < n; ++p)
        for (std::size_t r = 0; r < n; ++r)
            order.emplace_back(-total[p * n + r], static_cast<int>(p), static_cast<int>(r));
    std::sort(order.begin(), order.end());
    std::vector<int> rank_of(n, -1);
    std::vector<bool> taken(n, false);
    for (const auto& [neg, p, r] : order) {
        if (rank_of[static_cast<std::size_t>(p)] >= 0 || taken[static_cast<std::size_t>(r)]) continue;
        rank_of[static_cast<std::size_t>(p)] = r;
        taken[static_cast<std::size_t>(r)] = true;
    }
    std::vector<int> destination(part.size());
    for (std::size_t t = 0; t < part.size(); ++t) destination[t] = rank_of[static_cast<std::size_t>(part[t])];
    return destination;
}

}  // namespace remesh::mpi

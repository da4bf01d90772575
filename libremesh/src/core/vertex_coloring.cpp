// Deterministic parallel vertex colouring (Jones-Plassmann), see vertex_coloring.hpp.
#include "core/vertex_coloring.hpp"

#include <remesh/parallel.hpp>

#include "core/parallel_util.hpp"

#include <algorithm>
#include <cstdint>
#include <utility>

namespace remesh {

namespace {

/// splitmix64 finalizer: a fixed, well-mixed priority per handle (no state,
/// no seed): a hash spreads the rounds better than the handle order would on
/// meshes numbered along a sweep.
std::uint64_t priority(VertexId v) {
    std::uint64_t z = static_cast<std::uint64_t>(v) + 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/// v beats w: higher priority, ties (hash collisions) to the smaller handle.
bool beats(VertexId v, VertexId w) {
    const std::uint64_t pv = priority(v), pw = priority(w);
    return pv > pw || (pv == pw && v < w);
}

}  // namespace

VertexColoring color_vertices(const TetMesh& mesh, int threads) {
    const int nt = resolve_threads(threads);
    const long nv = mesh.vertex_capacity();
    const long ntets = mesh.tet_capacity();
    // Vertex graph in CSR form from the tets' edges, both directions; the
    // sorted, deduplicated list is unique, so the graph is too.
    std::vector<std::pair<VertexId, VertexId>> arcs(static_cast<size_t>(12 * ntets), {kNone, kNone});
    par::for_chunks(ntets, nt, [&](long begin, long end, long) {
        for (long t = begin; t < end; ++t) {
            if (!mesh.tet_alive(static_cast<TetId>(t))) continue;
            const TetVertices& v = mesh.tet(static_cast<TetId>(t));
            int k = 0;
            for (int i = 0; i < 4; ++i)
                for (int j = 0; j < 4; ++j)
                    if (i != j) arcs[static_cast<size_t>(12 * t + k++)] = {v[i], v[j]};
        }
    });
    arcs.erase(std::remove(arcs.begin(), arcs.end(), std::pair<VertexId, VertexId>{kNone, kNone}), arcs.end());
    par::sort(arcs, std::less<>(), nt);
    arcs.erase(std::unique(arcs.begin(), arcs.end()), arcs.end());
    std::vector<long> start(static_cast<size_t>(nv + 1), 0);
    for (const auto& a : arcs) ++start[static_cast<size_t>(a.first + 1)];
    for (long i = 0; i < nv; ++i) start[static_cast<size_t>(i + 1)] += start[static_cast<size_t>(i)];
    auto neighbors = [&](VertexId v) {
        return std::make_pair(arcs.begin() + start[static_cast<size_t>(v)], arcs.begin() + start[static_cast<size_t>(v + 1)]);
    };

    VertexColoring out;
    out.color.assign(static_cast<size_t>(nv), -1);
    std::vector<VertexId> pending;  // uncoloured vertices of alive tets, ascending
    for (VertexId v = 0; v < nv; ++v)
        if (mesh.vertex_alive(v) && start[static_cast<size_t>(v + 1)] > start[static_cast<size_t>(v)]) pending.push_back(v);
    std::vector<unsigned char> chosen;
    while (!pending.empty()) {
        ++out.rounds;
        const long np = static_cast<long>(pending.size());
        chosen.assign(static_cast<size_t>(np), 0);
        // Phase 1 (reads colours only): local maxima among uncoloured neighbours.
        par::for_chunks(np, nt, [&](long begin, long end, long) {
            for (long i = begin; i < end; ++i) {
                const VertexId v = pending[static_cast<size_t>(i)];
                bool top = true;
                const auto [b, e] = neighbors(v);
                for (auto it = b; it != e && top; ++it)
                    if (out.color[static_cast<size_t>(it->second)] < 0 && beats(it->second, v)) top = false;
                chosen[static_cast<size_t>(i)] = top;
            }
        });
        // Phase 2: the chosen vertices are pairwise non-adjacent, so each
        // reads colours that no one writes in this phase and writes its own.
        par::for_chunks(np, nt, [&](long begin, long end, long) {
            std::vector<unsigned char> used;
            for (long i = begin; i < end; ++i) {
                if (!chosen[static_cast<size_t>(i)]) continue;
                const VertexId v = pending[static_cast<size_t>(i)];
                used.assign(used.size(), 0);
                const auto [b, e] = neighbors(v);
                for (auto it = b; it != e; ++it) {
                    const int c = out.color[static_cast<size_t>(it->second)];
                    if (c < 0) continue;
                    if (static_cast<size_t>(c) >= used.size()) used.resize(static_cast<size_t>(c) + 1, 0);
                    used[static_cast<size_t>(c)] = 1;
                }
                int c = 0;
                while (static_cast<size_t>(c) < used.size() && used[static_cast<size_t>(c)]) ++c;
                out.color[static_cast<size_t>(v)] = c;
            }
        });
        std::vector<VertexId> rest;
        rest.reserve(pending.size());
        for (long i = 0; i < np; ++i)
            if (!chosen[static_cast<size_t>(i)]) rest.push_back(pending[static_cast<size_t>(i)]);
        pending.swap(rest);
    }
    for (int c : out.color) out.colors = std::max(out.colors, c + 1);
    out.offset.assign(static_cast<size_t>(out.colors + 1), 0);
    for (int c : out.color)
        if (c >= 0) ++out.offset[static_cast<size_t>(c + 1)];
    for (int c = 0; c < out.colors; ++c) out.offset[static_cast<size_t>(c + 1)] += out.offset[static_cast<size_t>(c)];
    out.members.resize(static_cast<size_t>(out.offset.back()));
    std::vector<long> fill(out.offset.begin(), out.offset.end() - 1);
    for (VertexId v = 0; v < nv; ++v) {
        const int c = out.color[static_cast<size_t>(v)];
        if (c >= 0) out.members[static_cast<size_t>(fill[static_cast<size_t>(c)]++)] = v;
    }
    return out;
}

bool is_valid_coloring(const TetMesh& mesh, const std::vector<int>& color) {
    if (static_cast<int>(color.size()) != mesh.vertex_capacity()) return false;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        const TetVertices& v = mesh.tet(t);
        for (int i = 0; i < 4; ++i) {
            if (color[static_cast<size_t>(v[i])] < 0) return false;
            for (int j = i + 1; j < 4; ++j)
                if (color[static_cast<size_t>(v[i])] == color[static_cast<size_t>(v[j])]) return false;
        }
    }
    return true;
}

}  // namespace remesh

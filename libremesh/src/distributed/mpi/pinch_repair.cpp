// Moving the arcs of edge-pinched parts away (pinch_repair.hpp).
#include "distributed/mpi/pinch_repair.hpp"

#include "distributed/mpi/face_links.hpp"
#include "distributed/mpi/migration.hpp"

#include <remesh/distributed.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <tuple>

namespace remesh::mpi {

namespace {

using FaceKey = std::array<VertexId, 3>;

int edge_slot(const TetVertices& t, std::size_t tet, VertexId a, VertexId b) {
    for (int e = 0; e < 6; ++e) {
        const VertexId x = t[kEdgeVertex[e][0]], y = t[kEdgeVertex[e][1]];
        if ((x == a && y == b) || (x == b && y == a)) return static_cast<int>(6 * tet) + e;
    }
    return -1;
}

struct Arcs {  // union-find over tet edges (slot 6t+e)
    std::vector<int> parent;
    explicit Arcs(std::size_t tets) : parent(6 * tets) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[static_cast<std::size_t>(x)] != x)
            x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        return x;
    }
    void join(int a, int b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
};

// Per edge of the part, its arcs: the groups of its tets joined by faces
// that contain the edge. Returns the tets of every arc but the largest
// (ties: the one with the lowest tet) of each pinched edge, by arc.
}  // namespace

std::vector<std::vector<std::size_t>> edge_pinched_arcs(const MeshData& m) {
    const std::size_t nt = m.tets.size();
    Arcs arcs(nt);
    std::map<FaceKey, std::size_t> seen;
    for (std::size_t t = 0; t < nt; ++t)
        for (int f = 0; f < 4; ++f) {
            const TetVertices& tv = m.tets[t];
            FaceKey k{tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]};
            std::sort(k.begin(), k.end());
            const auto [it, added] = seen.emplace(k, t);
            if (added) continue;
            const TetVertices& other = m.tets[it->second];
            for (int i = 0; i < 3; ++i)
                arcs.join(edge_slot(other, it->second, k[i], k[(i + 1) % 3]), edge_slot(tv, t, k[i], k[(i + 1) % 3]));
        }
    // (edge, arc root) -> tets
    std::map<std::pair<VertexId, VertexId>, std::map<int, std::vector<std::size_t>>> edges;
    for (std::size_t t = 0; t < nt; ++t)
        for (int e = 0; e < 6; ++e) {
            VertexId a = m.tets[t][kEdgeVertex[e][0]], b = m.tets[t][kEdgeVertex[e][1]];
            if (a > b) std::swap(a, b);
            edges[{a, b}][arcs.find(static_cast<int>(6 * t) + e)].push_back(t);
        }
    std::vector<std::vector<std::size_t>> out;
    for (auto& [edge, groups] : edges) {
        if (groups.size() < 2) continue;
        std::vector<std::vector<std::size_t>> g;
        for (auto& [root, tets] : groups) g.push_back(tets);
        std::sort(g.begin(), g.end(), [](const auto& x, const auto& y) {
            return x.size() != y.size() ? x.size() > y.size() : x.front() < y.front();
        });
        out.insert(out.end(), g.begin() + 1, g.end());
    }
    return out;
}

namespace {

// The rank across most of the arc's interface faces (ties: the lowest).
int arc_destination(const Comm& c, const FaceLinks& links, const std::vector<std::size_t>& arc) {
    std::map<int, int> votes;
    for (std::size_t t : arc)
        for (std::size_t s = 4 * t; s < 4 * t + 4; ++s)
            if (links.neighbor_rank[s] >= 0 && links.neighbor_rank[s] != c.rank) ++votes[links.neighbor_rank[s]];
    int best = c.rank, count = 0;
    for (const auto& [rank, n] : votes)
        if (n > count) std::tie(best, count) = std::tie(rank, n);
    return best;
}

}  // namespace

long repair_edge_pinches(const Comm& c, MeshPart& part, int passes, double* bytes, std::vector<std::uint8_t>* tags) {
    long moved = 0;
    for (int pass = 0;; ++pass) {
        std::string problem;
        const FaceLinks links = link_faces(c, part, {}, bytes, &problem);
        agree_on_problem(c, problem);
        std::vector<int> destination(part.mesh.tets.size(), c.rank);
        long mine = 0;
        for (const auto& arc : edge_pinched_arcs(part.mesh)) {
            const int d = arc_destination(c, links, arc);
            for (std::size_t t : arc)
                if (destination[t] == c.rank && d != c.rank) {
                    destination[t] = d;
                    ++mine;
                }
        }
        const long total = static_cast<long>(sum(c, static_cast<long long>(mine)));
        if (total == 0) return moved;
        agree_on_problem(c, pass < passes ? "" : "parts still pinch along an edge after " + std::to_string(passes) +
                                                     " repairs of the partition");
        moved += total;
        *bytes += migrate_tagged(c, part, destination, tags);
    }
}

}  // namespace remesh::mpi

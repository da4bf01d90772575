// Moving the arcs of edge-pinched parts away (pinch_repair.hpp).
#include "distributed/mpi/pinch_repair.hpp"

#include "distributed/mpi/face_links.hpp"
#include "distributed/mpi/migration.hpp"

#include <remesh/distributed.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <numeric>
#include <cstdint>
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
    // Flat sorted arrays throughout: a map node per face or edge would weigh
    // more than the part itself.
    Arcs arcs(nt);
    {
        // The face list goes before the edge list is made.
        std::vector<std::pair<FaceKey, std::uint32_t>> faces;  // (sorted vertices, tet)
        faces.reserve(4 * nt);
        for (std::size_t t = 0; t < nt; ++t)
            for (int f = 0; f < 4; ++f) {
                const TetVertices& tv = m.tets[t];
                FaceKey k{tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]};
                std::sort(k.begin(), k.end());
                faces.emplace_back(k, static_cast<std::uint32_t>(t));
            }
        std::sort(faces.begin(), faces.end());
        for (std::size_t i = 0; i + 1 < faces.size(); ++i) {
            if (faces[i].first != faces[i + 1].first) continue;
            const FaceKey& k = faces[i].first;
            const std::size_t a = faces[i].second, b = faces[i + 1].second;
            for (int e = 0; e < 3; ++e)
                arcs.join(edge_slot(m.tets[a], a, k[e], k[(e + 1) % 3]), edge_slot(m.tets[b], b, k[e], k[(e + 1) % 3]));
        }
    }
    std::vector<std::tuple<VertexId, VertexId, int, std::uint32_t>> edges;  // (a < b, arc root, tet)
    edges.reserve(6 * nt);
    for (std::size_t t = 0; t < nt; ++t)
        for (int e = 0; e < 6; ++e) {
            VertexId a = m.tets[t][kEdgeVertex[e][0]], b = m.tets[t][kEdgeVertex[e][1]];
            if (a > b) std::swap(a, b);
            edges.emplace_back(a, b, arcs.find(static_cast<int>(6 * t) + e), static_cast<std::uint32_t>(t));
        }
    std::sort(edges.begin(), edges.end());
    std::vector<std::vector<std::size_t>> out;
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) && std::get<1>(edges[j]) == std::get<1>(edges[i])) ++j;
        if (std::get<2>(edges[i]) != std::get<2>(edges[j - 1])) {  // two arcs or more
            std::vector<std::vector<std::size_t>> g;
            for (std::size_t k = i; k < j; ++k) {
                if (k == i || std::get<2>(edges[k]) != std::get<2>(edges[k - 1])) g.emplace_back();
                g.back().push_back(std::get<3>(edges[k]));
            }
            std::sort(g.begin(), g.end(), [](const auto& x, const auto& y) {
                return x.size() != y.size() ? x.size() > y.size() : x.front() < y.front();
            });
            out.insert(out.end(), g.begin() + 1, g.end());
        }
        i = j;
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
        // The arcs first: the links (which the migration before has
        // checked) are made only if some part pinches.
        const std::vector<std::vector<std::size_t>> arcs = edge_pinched_arcs(part.mesh);
        if (max(c, static_cast<long long>(arcs.size())) == 0) return moved;
        std::string problem;
        const FaceLinks links = link_faces(c, part, {}, bytes, &problem);
        agree_on_problem(c, problem);
        std::vector<int> destination(part.mesh.tets.size(), c.rank);
        long mine = 0;
        for (const auto& arc : arcs) {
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

// Size limits on local operations, §6.2 (the rule is in size_limits.hpp).
#include "size/size_limits.hpp"

#include <algorithm>

namespace remesh {

namespace {
using Edge = std::pair<VertexId, VertexId>;
Edge edge(VertexId a, VertexId b) { return a < b ? Edge{a, b} : Edge{b, a}; }
}  // namespace

SizeBounds neighbourhood_bounds(const TetMesh& mesh, const SizeLimits& limits, const std::vector<TetId>& tets) {
    SizeBounds b{limits.shortest, limits.longest};
    for (TetId t : tets) {
        const auto& v = mesh.tet(t);
        for (const auto& e : kEdgeVertex) limits.widen(limits.ratio(mesh.point(v[e[0]]), mesh.point(v[e[1]])), b.lo, b.hi);
    }
    return b;
}

bool replacement_within_limits(const TetMesh& mesh, const SizeLimits& limits, const std::vector<TetId>& old_tets,
                               const std::vector<TetVertices>& new_tets) {
    std::vector<Edge> old_edges;
    old_edges.reserve(old_tets.size() * 6);
    for (TetId t : old_tets) {
        const auto& v = mesh.tet(t);
        for (const auto& e : kEdgeVertex) old_edges.push_back(edge(v[e[0]], v[e[1]]));
    }
    std::sort(old_edges.begin(), old_edges.end());
    old_edges.erase(std::unique(old_edges.begin(), old_edges.end()), old_edges.end());
    SizeBounds b{limits.shortest, limits.longest};
    for (const Edge& x : old_edges) limits.widen(limits.ratio(mesh.point(x.first), mesh.point(x.second)), b.lo, b.hi);
    std::vector<Edge> checked;
    for (const TetVertices& v : new_tets)
        for (const auto& e : kEdgeVertex) {
            const Edge x = edge(v[e[0]], v[e[1]]);
            if (std::binary_search(old_edges.begin(), old_edges.end(), x)) continue;
            if (std::find(checked.begin(), checked.end(), x) != checked.end()) continue;
            checked.push_back(x);
            if (!b.within(limits.ratio(mesh.point(x.first), mesh.point(x.second)))) return false;
        }
    return true;
}

bool vertex_edges_within(const TetMesh& mesh, const SizeLimits& limits, VertexId v, const SizeBounds& bounds) {
    std::vector<VertexId> n;
    mesh.vertex_neighbors(v, n);
    const Vec3& x = mesh.point(v);
    for (VertexId w : n)
        if (!bounds.within(limits.ratio(x, mesh.point(w)))) return false;
    return true;
}

bool move_within_limits(const TetMesh& mesh, const SizeLimits& limits, VertexId v, const Vec3& x,
                        const std::vector<VertexId>& neighbors) {
    const Vec3& x0 = mesh.point(v);
    for (VertexId w : neighbors) {
        const Vec3& p = mesh.point(w);
        if (!limits.changed_ok(x0, p, x, p)) return false;
    }
    return true;
}

void VertexEdgeSnapshot::take(const TetMesh& mesh, VertexId vertex) {
    v = vertex;
    position = mesh.point(vertex);
    std::vector<VertexId> n;
    mesh.vertex_neighbors(vertex, n);
    neighbors.clear();
    for (VertexId w : n) neighbors.emplace_back(w, mesh.point(w));
}

bool vertex_edges_within_limits(const TetMesh& mesh, const SizeLimits& limits, VertexId v,
                                const VertexEdgeSnapshot& before, const SizeBounds& bounds) {
    std::vector<VertexId> n;
    mesh.vertex_neighbors(v, n);
    const Vec3& x = mesh.point(v);
    for (VertexId w : n) {
        const Vec3& p = mesh.point(w);
        auto it = std::lower_bound(before.neighbors.begin(), before.neighbors.end(), w,
                                   [](const std::pair<VertexId, Vec3>& a, VertexId id) { return a.first < id; });
        const bool existed = before.v == v && it != before.neighbors.end() && it->first == w;
        if (existed ? !limits.changed_ok(before.position, it->second, x, p) : !bounds.within(limits.ratio(x, p)))
            return false;
    }
    return true;
}

}  // namespace remesh

// Optimal star-shaped cavity, §3.4.1 (Listing 3.1) and §3.4.4.
#include "ops/optimal_cavity.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace remesh {

namespace {

enum Label : std::uint8_t { unlabeled, cavity, anti_cavity };

// Node 0..n-1: tets of the subgraph; ghost nodes stand for the outside of a
// boundary face or for tets beyond the depth limit (they always survive).
struct Graph {
    std::vector<TetId> tet;        // kNone for ghosts
    std::vector<int> depth;
    std::vector<Label> label;
    struct Edge {
        int from, to;
        double weight;   // quality of conv(p, shared face), exaggerated by depth
        TetId owner;     // tet whose face is cut if 'from' is deleted and 'to' survives
        int face;        // local face of owner
        bool in_h = false;
    };
    std::vector<Edge> edges;
    std::vector<std::vector<int>> out, in;  // edge indices
    int add_node(TetId t, int d) {
        tet.push_back(t);
        depth.push_back(d);
        label.push_back(unlabeled);
        out.emplace_back();
        in.emplace_back();
        return static_cast<int>(tet.size()) - 1;
    }
    void add_edge(int from, int to, double w, TetId owner, int face) {
        edges.push_back({from, to, w, owner, face});
        out[from].push_back(static_cast<int>(edges.size()) - 1);
        in[to].push_back(static_cast<int>(edges.size()) - 1);
    }
};

// Listing 3.1 lines 18-22 and 23-26, iteratively (no recursion depth limits).
void mark_cavity(Graph& g, int start) {
    std::vector<int> stack{start};
    while (!stack.empty()) {
        const int w = stack.back();
        stack.pop_back();
        if (g.label[w] != unlabeled && w != start) continue;
        if (g.label[w] == anti_cavity) continue;
        g.label[w] = cavity;
        for (int e : g.in[w])
            if (g.label[g.edges[e].from] == unlabeled) stack.push_back(g.edges[e].from);
        for (int e : g.out[w])
            if (g.edges[e].in_h && g.label[g.edges[e].to] == unlabeled) stack.push_back(g.edges[e].to);
    }
}

void mark_anti(Graph& g, int start) {
    std::vector<int> stack{start};
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        if (g.label[v] == cavity) continue;
        if (g.label[v] == anti_cavity && v != start) continue;
        g.label[v] = anti_cavity;
        for (int e : g.out[v])
            if (g.label[g.edges[e].to] == unlabeled) stack.push_back(g.edges[e].to);
        for (int e : g.in[v])
            if (g.edges[e].in_h && g.label[g.edges[e].from] == unlabeled) stack.push_back(g.edges[e].from);
    }
}

TetVertices coned(const TetMesh& m, TetId t, int face) {
    TetVertices v = m.tet(t);
    v[face] = kNone;  // the new vertex takes the place of the apex opposite the face
    return v;
}

double coned_quality(const TetMesh& m, TetId t, int face, const Vec3& p, const QualityOptions& q) {
    const TetVertices& v = m.tet(t);
    Vec3 x[4];
    for (int i = 0; i < 4; ++i) x[i] = i == face ? p : m.point(v[i]);
    return tet_quality(q, x[0], x[1], x[2], x[3]);
}

}  // namespace

bool find_optimal_cavity(const TetMesh& m, const Vec3& p, const std::vector<TetId>& roots,
                         const std::vector<FaceRef>& split, const QualityOptions& q, const CavityOptions& opt,
                         Cavity& out) {
    auto is_split = [&](TetId t, int f) { return std::find(split.begin(), split.end(), FaceRef{t, f}) != split.end(); };
    out = Cavity{};
    Graph g;
    std::unordered_map<TetId, int> node_of;
    auto factor = [&](int depth) { return opt.depth_factor[std::min<int>(depth, 4)]; };
    // Does t occlude its neighbour across face f from p? (p on t's side of the
    // outward face; coplanar: directed away from t, decided once per face.)
    auto occludes = [&](TetId t, int f) {
        auto fv = m.face_vertices(t, f);
        return orient3d(m.point(fv[0]), m.point(fv[1]), m.point(fv[2]), p) <= 0;
    };
    // Phase 1 (§3.4.4): tets reachable from the roots by directed paths of
    // length <= max_depth; breadth-first, so depth is the minimum over parents.
    for (TetId r : roots)
        if (node_of.emplace(r, static_cast<int>(g.tet.size())).second) g.add_node(r, 0);
    for (size_t i = 0; i < g.tet.size(); ++i) {
        const TetId t = g.tet[i];
        if (g.depth[i] >= opt.max_depth) continue;
        for (int f = 0; f < 4; ++f) {
            const TetId w = m.neighbor(t, f);
            if (w == kNone || node_of.count(w) || !occludes(t, f)) continue;
            node_of.emplace(w, static_cast<int>(g.tet.size()));
            g.add_node(w, g.depth[i] + 1);
        }
    }
    // Phase 2: edges between subgraph tets, and ghost nodes for boundary faces
    // and for tets outside the subgraph (they always survive).
    const int ntets = static_cast<int>(g.tet.size());
    for (int n = 0; n < ntets; ++n) {
        const TetId t = g.tet[n];
        for (int f = 0; f < 4; ++f) {
            const TetId w = m.neighbor(t, f);
            if (w == kNone) {
                if (is_split(t, f)) continue;  // split by p, not coned
                auto fv = m.face_vertices(t, f);
                const int side = orient3d(m.point(fv[0]), m.point(fv[1]), m.point(fv[2]), p);
                const int ghost = g.add_node(kNone, g.depth[n] + 1);
                if (side == 0) {
                    g.add_edge(n, ghost, 0.0, t, f);  // coplanar with p (flat facet): coning is degenerate
                } else if (side < 0) g.add_edge(n, ghost, coned_quality(m, t, f, p, q) * factor(g.depth[n]), t, f);
                else g.add_edge(ghost, n, -INFINITY, kNone, -1);  // non-convex: the outside occludes t
                continue;
            }
            auto it = node_of.find(w);
            if (it != node_of.end()) {
                const int wn = it->second;
                if (wn < n) continue;  // added from w's side
                if (occludes(t, f)) g.add_edge(n, wn, coned_quality(m, t, f, p, q) * factor(g.depth[n]), t, f);
                else {
                    const int wf = m.neighbor_face(t, f);
                    g.add_edge(wn, n, coned_quality(m, w, wf, p, q) * factor(g.depth[wn]), w, wf);
                }
                continue;
            }
            const int ghost = g.add_node(kNone, g.depth[n] + 1);
            if (occludes(t, f)) g.add_edge(n, ghost, coned_quality(m, t, f, p, q) * factor(g.depth[n]), t, f);
            else g.add_edge(ghost, n, -INFINITY, kNone, -1);
        }
    }
    std::vector<int> order(g.edges.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return g.edges[a].weight < g.edges[b].weight; });
    // Listing 3.1, with `forced` nodes made anti-cavity up front (they
    // survive, and so does everything they occlude).
    std::vector<int> forced;
    auto label = [&]() {
        std::fill(g.label.begin(), g.label.end(), unlabeled);
        for (auto& E : g.edges) E.in_h = false;
        for (int n = 0; n < static_cast<int>(g.tet.size()); ++n)
            if (g.depth[n] == 0) mark_cavity(g, n);
        for (int n = 0; n < static_cast<int>(g.tet.size()); ++n)
            if (g.tet[n] == kNone && g.label[n] == unlabeled) mark_anti(g, n);
        for (int n : forced)
            if (g.label[n] == unlabeled) mark_anti(g, n);
        for (int e : order) {
            auto& E = g.edges[e];
            const Label lv = g.label[E.from], lw = g.label[E.to];
            if (lv == cavity) {
                if (lw == unlabeled) mark_cavity(g, E.to);
            } else if (lv == unlabeled) {
                if (lw == anti_cavity) mark_anti(g, E.from);
                else if (lw == unlabeled) E.in_h = true;
            }
        }
    };
    std::vector<VertexId> deleted;
    for (int round = 0;; ++round) {
        label();
        out.tets.clear();
        out.new_tets.clear();
        // A root reached by anti-cavity propagation means no star-shaped cavity.
        for (int n = 0; n < static_cast<int>(g.tet.size()); ++n) {
            if (g.depth[n] == 0 && g.label[n] != cavity) return false;
            if (g.label[n] == cavity && g.tet[n] != kNone) out.tets.push_back(g.tet[n]);
        }
        // J: cone p to every face of the cavity boundary (except faces containing p).
        std::sort(out.tets.begin(), out.tets.end());
        out.worst_new = INFINITY;
        for (TetId t : out.tets)
            for (int f = 0; f < 4; ++f) {
                const TetId w = m.neighbor(t, f);
                if (w != kNone && std::binary_search(out.tets.begin(), out.tets.end(), w)) continue;
                if (w == kNone && is_split(t, f)) continue;
                const double qn = coned_quality(m, t, f, p, q);
                if (!(qn > 0)) return false;
                out.worst_new = std::min(out.worst_new, qn);
                out.new_tets.push_back(coned(m, t, f));
            }
        if (out.new_tets.empty()) return false;
        if (!opt.keep_vertices) return true;
        // Vertices of I that no tet of J keeps would be deleted by the
        // insertion: not allowed with keep_vertices (size control).
        std::vector<VertexId> kept;
        for (const auto& t : out.new_tets)
            for (VertexId v : t)
                if (v != kNone) kept.push_back(v);
        std::sort(kept.begin(), kept.end());
        deleted.clear();
        for (TetId t : out.tets)
            for (VertexId v : m.tet(t))
                if (!std::binary_search(kept.begin(), kept.end(), v)) deleted.push_back(v);
        if (deleted.empty()) return true;
        if (round >= opt.keep_vertices_rounds) return false;
        std::sort(deleted.begin(), deleted.end());
        deleted.erase(std::unique(deleted.begin(), deleted.end()), deleted.end());
        // Keep each such vertex by making its deepest non-root cavity tet
        // anti-cavity: a face at the vertex then bounds the cavity.
        bool progress = false;
        for (VertexId v : deleted) {
            int best = -1;
            for (TetId t : out.tets) {
                if (m.local_index(t, v) < 0) continue;
                const int n = node_of.at(t);
                if (g.depth[n] == 0) continue;
                if (best < 0 || g.depth[n] > g.depth[best]) best = n;
            }
            if (best < 0) return false;  // only roots hold it: cannot be kept
            forced.push_back(best);
            progress = true;
        }
        if (!progress) return false;
    }
}

}  // namespace remesh

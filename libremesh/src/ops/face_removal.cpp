// Face removal (§3.1.2): 2-3 flips, Shewchuk's optimal multi-face removal,
// and 2-2 flips on a flat boundary (§3.1, Figure 3.2; §4.2.2).
//
// Formulation of the multi-face DP (Shewchuk, "Two discrete optimization
// algorithms for the topological improvement of tetrahedral meshes").
// Orient every sandwiched face g = (u, v, w) so that b lies on its positive
// side. Neighbouring sandwiched faces then traverse their shared edge in
// opposite directions, and removing a set F creates, for every boundary edge
// (u, v) of the union of F traversed as in its face, the tet (a, b, u, v).
// The cost of F is min over its boundary edges of q(edge) (-inf for a tet that
// is not exactly positive). Root the dual graph at f; for a face g whose
// parent is in F (or g = f),
//     best(g) = min over the edges e of g other than the parent edge of
//               { max(q(e), best(child across e))  if e leads to a tree child,
//               { q(e)                             otherwise,
// where max(...) chooses between leaving the child out (e is a boundary edge)
// and taking it (e becomes interior, the child's subtree decides). best(f) is
// the optimum over subtrees containing f, found in O(n). An edge of the graph
// that is not a tree edge is always priced as a boundary edge from both sides;
// since the two faces traverse it in opposite directions, one of the two tets
// (a,b,u,v), (a,b,v,u) is not positive, so a set containing both faces is
// never chosen: exactly the sets whose union is not a disk without interior
// vertices are excluded. With one cycle, every spanning tree (drop one cycle
// edge) is tried, which makes the search exact.
#include "ops/face_removal.hpp"

#include "ops/edge_removal.hpp"
#include "size/size_limits.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <limits>

namespace remesh {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr double kPosInf = std::numeric_limits<double>::infinity();

using Face = SandwichedFaces::Face;

double new_tet_quality(const TetMesh& mesh, VertexId a, VertexId b, VertexId u, VertexId v, const QualityOptions& q) {
    const TetVertices t{a, b, u, v};
    return positively_oriented(mesh, t) ? tet_quality(mesh, t, q) : kNegInf;
}

int find_face(const SandwichedFaces& g, TetId ta) {
    for (size_t i = 0; i < g.faces.size(); ++i)
        if (g.faces[i].ta == ta) return static_cast<int>(i);
    return -1;
}

// Fills q[] and nbr[] of face i, appending newly found sandwiched faces.
void explore_face(const TetMesh& mesh, SandwichedFaces& g, int i, const QualityOptions& q, int max_faces) {
    const Face face = g.faces[i];  // copy: g.faces may grow
    for (int e = 0; e < 3; ++e) {
        const VertexId u = face.v[e], w = face.v[(e + 1) % 3], o = face.v[(e + 2) % 3];
        g.faces[i].q[e] = new_tet_quality(mesh, g.a, g.b, u, w, q);
        // Across faces (a,u,w) and (b,u,w): sandwiched iff both tets share the apex x.
        const int fa = mesh.local_index(face.ta, o), fb = mesh.local_index(face.tb, o);
        const TetId na = mesh.neighbor(face.ta, fa), nb = mesh.neighbor(face.tb, fb);
        if (na == kNone || nb == kNone) continue;
        const VertexId xa = mesh.tet(na)[mesh.neighbor_face(face.ta, fa)];
        const VertexId xb = mesh.tet(nb)[mesh.neighbor_face(face.tb, fb)];
        if (xa != xb) continue;
        if (mesh.tet_label(na) != mesh.tet_label(face.ta) || mesh.tet_label(nb) != mesh.tet_label(face.ta)) continue;
        int j = find_face(g, na);
        if (j < 0) {
            if (static_cast<int>(g.faces.size()) >= max_faces) continue;
            Face nf;
            nf.v = {w, u, xa};  // shared edge reversed: b stays on the positive side
            nf.ta = na;
            nf.tb = nb;
            j = static_cast<int>(g.faces.size());
            g.faces.push_back(nf);
        }
        g.faces[i].nbr[e] = j;
    }
}

// Breadth-first spanning tree of the dual graph from face 0, ignoring the
// edge (skip_i, skip_j). Returns the visiting order; parent[0] = -1.
std::vector<int> spanning_tree(const SandwichedFaces& g, int skip_i, int skip_j, std::vector<int>& parent) {
    const int n = static_cast<int>(g.faces.size());
    parent.assign(n, -2);  // -2 = unvisited
    parent[0] = -1;
    std::vector<int> order{0};
    for (size_t k = 0; k < order.size(); ++k) {
        const int i = order[k];
        for (int j : g.faces[i].nbr) {
            if (j < 0 || parent[j] != -2) continue;
            if ((i == skip_i && j == skip_j) || (i == skip_j && j == skip_i)) continue;
            parent[j] = i;
            order.push_back(j);
        }
    }
    return order;
}

// The tree DP of the file comment over one spanning tree.
FaceSetChoice tree_dp(const SandwichedFaces& g, int skip_i, int skip_j) {
    std::vector<int> parent;
    const std::vector<int> order = spanning_tree(g, skip_i, skip_j, parent);
    std::vector<double> best(g.faces.size(), kPosInf);
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const int i = *it;
        double v = kPosInf;
        for (int e = 0; e < 3; ++e) {
            const int j = g.faces[i].nbr[e];
            if (j >= 0 && j == parent[i]) continue;  // interior edge to the parent
            const double qe = g.faces[i].q[e];
            v = std::min(v, (j >= 0 && parent[j] == i) ? std::max(qe, best[j]) : qe);
        }
        best[i] = v;
    }
    FaceSetChoice out;
    out.quality = best[0];
    if (!out.valid()) return out;
    out.faces.push_back(0);
    for (size_t k = 0; k < out.faces.size(); ++k) {
        const int i = out.faces[k];
        for (int e = 0; e < 3; ++e) {
            const int j = g.faces[i].nbr[e];
            if (j >= 0 && parent[j] == i && best[j] > g.faces[i].q[e]) out.faces.push_back(j);
        }
    }
    return out;
}

// The edges of the unique cycle of a unicyclic dual graph, as face pairs.
std::vector<std::pair<int, int>> cycle_edges(const SandwichedFaces& g) {
    std::vector<int> parent;
    spanning_tree(g, -1, -1, parent);
    int p = -1, q = -1;
    for (int i = 0; i < static_cast<int>(g.faces.size()) && p < 0; ++i)
        for (int j : g.faces[i].nbr)
            if (j > i && parent[j] != i && parent[i] != j) {
                p = i;
                q = j;
                break;
            }
    std::vector<std::pair<int, int>> edges{{p, q}};
    std::vector<char> above_p(g.faces.size(), 0);
    for (int x = p; x >= 0; x = parent[x]) above_p[x] = 1;
    int lca = q;
    while (!above_p[lca]) {
        edges.push_back({lca, parent[lca]});
        lca = parent[lca];
    }
    for (int x = p; x != lca; x = parent[x]) edges.push_back({x, parent[x]});
    return edges;
}

bool try_face_set(TetMesh& mesh, const SandwichedFaces& g, const OpContext& ctx, bool multi, OpKind kind,
                  OpOutcome& out) {
    detail::OpTimer timer(ctx, kind);
    // Size limits (§6.2): every face removal creates exactly one edge, ab,
    // judged against the removed tets in apply_replacement.
    const FaceSetChoice choice = optimal_face_set(g, multi);
    if (!choice.valid()) return false;
    std::vector<TetId> old_tets;
    std::vector<char> chosen(g.faces.size(), 0);
    for (int i : choice.faces) {
        old_tets.push_back(g.faces[i].ta);
        old_tets.push_back(g.faces[i].tb);
        chosen[i] = 1;
    }
    if (ctx.require_improvement && !(choice.quality > worst_quality(mesh, old_tets, ctx.quality)))
        return false;
    std::vector<TetVertices> new_tets;  // one per boundary edge of the union (§3.1.2)
    for (int i : choice.faces)
        for (int e = 0; e < 3; ++e) {
            const int j = g.faces[i].nbr[e];
            if (j >= 0 && chosen[j]) continue;
            new_tets.push_back({g.a, g.b, g.faces[i].v[e], g.faces[i].v[(e + 1) % 3]});
        }
    if (new_tets.size() != choice.faces.size() + 2) return false;  // not a disk (cannot happen)
    if (!detail::apply_replacement(mesh, old_tets, new_tets, ctx, out)) return false;
    timer.success(choice.faces.size() == 1 ? OpKind::face_removal : OpKind::multi_face_removal);
    return true;
}

}  // namespace

SandwichedFaces sandwiched_faces(const TetMesh& mesh, TetId t, int f, const QualityOptions& q, int max_faces) {
    SandwichedFaces g;
    const TetId t1 = mesh.neighbor(t, f);
    if (t1 == kNone || mesh.tet_label(t) != mesh.tet_label(t1)) return g;  // boundary or region interface
    g.a = mesh.tet(t)[f];
    g.b = mesh.tet(t1)[mesh.neighbor_face(t, f)];
    Face f0;
    f0.v = mesh.face_vertices(t, f);  // outward from t: b on the positive side
    f0.ta = t;
    f0.tb = t1;
    g.faces.push_back(f0);
    for (size_t i = 0; i < g.faces.size(); ++i) explore_face(mesh, g, static_cast<int>(i), q, std::max(1, max_faces));
    return g;
}

FaceSetChoice optimal_face_set(const SandwichedFaces& g, bool multi) {
    FaceSetChoice out;
    if (g.faces.empty()) return out;
    if (!multi || g.faces.size() == 1) {  // 2-3 flip: the three edges of f bound the set
        const auto& q = g.faces[0].q;
        out.quality = std::min({q[0], q[1], q[2]});
        if (out.valid()) out.faces = {0};
        return out;
    }
    long degree_sum = 0;
    for (const Face& face : g.faces)
        for (int j : face.nbr) degree_sum += j >= 0;
    const long cycles = degree_sum / 2 - static_cast<long>(g.faces.size()) + 1;
    if (cycles != 1) return tree_dp(g, -1, -1);
    for (const auto& [i, j] : cycle_edges(g)) {
        FaceSetChoice c = tree_dp(g, i, j);
        if (c.quality > out.quality) out = std::move(c);
    }
    return out;
}

OpOutcome flip_22(TetMesh& mesh, TetId t, int f, const OpContext& ctx) {
    const TetId t1 = mesh.neighbor(t, f);
    if (t1 == kNone) return {};
    const auto fv = mesh.face_vertices(t, f);
    EdgeRing ring;
    for (int e = 0; e < 3; ++e) {
        const VertexId u = fv[e], w = fv[(e + 1) % 3], o = fv[(e + 2) % 3];
        // Edge uw is a boundary edge between a face of t and a face of t1.
        if (!mesh.is_boundary_face(t, mesh.local_index(t, o)) || !mesh.is_boundary_face(t1, mesh.local_index(t1, o)))
            continue;
        detail::ring_from_tet(mesh, t, u, w, ring);
        if (ring.tets.size() != 2 || !detail::boundary_ring_flippable(mesh, ring, ctx)) continue;
        OpOutcome out = detail::remove_edge_ring(mesh, ring, ctx, OpKind::flip_22);
        if (out.changed) return out;
    }
    return {};
}

OpOutcome remove_face(TetMesh& mesh, TetId t, int f, const OpContext& ctx, const FaceRemovalOptions& opt) {
    if (mesh.is_boundary_face(t, f)) return {};
    OpOutcome out;
    if (opt.flip_23) {
        const bool multi = opt.multi_face;
        const SandwichedFaces g = sandwiched_faces(mesh, t, f, ctx.quality, multi ? opt.max_faces : 1);
        const OpKind kind = multi && g.faces.size() > 1 ? OpKind::multi_face_removal : OpKind::face_removal;
        if (!g.faces.empty() && try_face_set(mesh, g, ctx, multi, kind, out)) return out;
    }
    if (opt.flip_22) return flip_22(mesh, t, f, ctx);
    return out;
}

}  // namespace remesh

// TopologicalPass (§4.2.2, Listing 4.2).
#include "passes/topological_pass.hpp"

#include "core/parallel_util.hpp"
#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "passes/speculative_rounds.hpp"

#include <algorithm>
#include <array>
#include <unordered_set>

namespace remesh {

namespace {

struct EdgeItem {
    VertexId a, b;
    TetId hint;  // a tet of K that had the edge
};

struct FaceItem {
    std::array<VertexId, 3> v;  // sorted
    TetId hint;
};

// Membership of the working set K -> K' (Listing 4.2, line 9), plus the ids
// ever inserted: members() visits only those, so that a pass over the few
// tets of a cavity (§3.4.2) costs O(|K|), not O(tets of the mesh). A small
// set is a hash set; from kFlagsFrom members on, flags by id (a whole-mesh
// pass). Flags from the start made every cavity's pass fill them up to its
// largest tet id: O(mesh) per insertion, which dominated insertion on parts
// of millions of tets.
class TetSet {
public:
    void insert(TetId t) {
        if (m_flags) {
            flag(t);
        } else {
            m_small.insert(t);
            if (static_cast<long>(m_small.size()) >= kFlagsFrom) to_flags();
        }
        m_ids.push_back(t);
    }
    void update(const OpOutcome& o) {
        for (TetId t : o.removed) erase(t);
        for (TetId t : o.created) insert(t);  // after the removals: slots are reused
    }
    // The members in ascending order.
    std::vector<TetId> members(const TetMesh& mesh) {
        std::sort(m_ids.begin(), m_ids.end());
        m_ids.erase(std::unique(m_ids.begin(), m_ids.end()), m_ids.end());
        std::vector<TetId> out;
        out.reserve(m_ids.size());
        for (TetId t : m_ids)
            if (contains(t) && t < mesh.tet_capacity() && mesh.tet_alive(t)) out.push_back(t);
        return out;
    }

private:
    static constexpr long kFlagsFrom = 4096;

    bool contains(TetId t) const {
        if (m_flags) return t < static_cast<TetId>(m_in.size()) && m_in[static_cast<std::size_t>(t)];
        return m_small.count(t) != 0;
    }
    void erase(TetId t) {
        if (m_flags) {
            if (t < static_cast<TetId>(m_in.size())) m_in[static_cast<std::size_t>(t)] = 0;
        } else {
            m_small.erase(t);
        }
    }
    void flag(TetId t) {
        if (t >= static_cast<TetId>(m_in.size())) m_in.resize(static_cast<std::size_t>(t) + 1, 0);
        m_in[static_cast<std::size_t>(t)] = 1;
    }
    void to_flags() {
        m_flags = true;
        for (TetId t : m_small) flag(t);
        m_small = {};
    }

    bool m_flags = false;
    std::unordered_set<TetId> m_small;
    std::vector<char> m_in;
    std::vector<TetId> m_ids;
};

bool contains(const TetMesh& mesh, TetId t, VertexId v) { return mesh.local_index(t, v) >= 0; }

// The candidate lists, sorted by key and deduplicated keeping the first hint
// of each key. A list the speculative rounds will process (threads > 0 and
// at least kSpeculativeMinCandidates keys) is sorted by par::sort by key and
// hint, a strict total order, so that the list — and which hint is kept — is
// the same on all threads (docs/parallel.md, rules); any other list exactly
// as the sequential passes sort it (std::sort by key), so that passes below
// the threshold keep the sequential result.
template <class Item, class KeyLess, class Gather>
std::vector<Item> sorted_candidates(int threads, KeyLess key_less, Gather gather) {
    std::vector<Item> items;
    auto same_key = [&](const Item& x, const Item& y) { return !key_less(x, y) && !key_less(y, x); };
    gather(items);
    if (threads > 0 && static_cast<long>(items.size()) >= kSpeculativeMinCandidates) {
        par::sort(items, [&](const Item& x, const Item& y) {
            return key_less(x, y) || (!key_less(y, x) && x.hint < y.hint);
        }, threads);
        items.erase(std::unique(items.begin(), items.end(), same_key), items.end());
        if (static_cast<long>(items.size()) >= kSpeculativeMinCandidates) {
            items.shrink_to_fit();
            return items;
        }
        items.clear();
        gather(items);  // few keys after all: the sequential order
    }
    std::sort(items.begin(), items.end(), key_less);
    items.erase(std::unique(items.begin(), items.end(), same_key), items.end());
    // Each edge and face is listed by each of its tets (an edge by ~5): the
    // lists shrink to their keys before the next one is gathered. With the
    // growth slack of both raw lists, a whole-mesh pass peaked at ~200 bytes
    // per tet above the mesh (armadillo_large: the run's peak).
    items.shrink_to_fit();
    return items;
}

std::vector<EdgeItem> collect_edges(const TetMesh& mesh, const std::vector<TetId>& K, int threads) {
    return sorted_candidates<EdgeItem>(
        threads, [](const EdgeItem& x, const EdgeItem& y) { return x.a < y.a || (x.a == y.a && x.b < y.b); },
        [&](std::vector<EdgeItem>& edges) {
            edges.reserve(6 * K.size());
            for (TetId t : K) {
                if (!mesh.tet_alive(t)) continue;
                const auto& v = mesh.tet(t);
                for (const auto& e : kEdgeVertex)
                    edges.push_back({std::min(v[e[0]], v[e[1]]), std::max(v[e[0]], v[e[1]]), t});
            }
        });
}

std::vector<FaceItem> collect_faces(const TetMesh& mesh, const std::vector<TetId>& K, int threads) {
    return sorted_candidates<FaceItem>(
        threads, [](const FaceItem& x, const FaceItem& y) { return x.v < y.v; },
        [&](std::vector<FaceItem>& faces) {
            faces.reserve(4 * K.size());
            for (TetId t : K) {
                if (!mesh.tet_alive(t)) continue;
                for (int f = 0; f < 4; ++f) {
                    auto fv = mesh.face_vertices(t, f);
                    std::sort(fv.begin(), fv.end());
                    faces.push_back({fv, t});
                }
            }
        });
}

// A tet containing edge (a, b), or kNone if the edge no longer exists.
TetId locate_edge(const TetMesh& mesh, const EdgeItem& e) {
    if (mesh.tet_alive(e.hint) && contains(mesh, e.hint, e.a) && contains(mesh, e.hint, e.b)) return e.hint;
    return mesh.find_edge_tet(e.a, e.b);
}

// A tet t and local face f equal to the face, or false if it no longer exists.
bool locate_face(const TetMesh& mesh, const FaceItem& face, TetId& t, int& f) {
    auto local_face = [&](TetId x) {
        for (int i = 0; i < 4; ++i)
            if (!std::count(face.v.begin(), face.v.end(), mesh.tet(x)[i])) return i;
        return -1;
    };
    auto has_face = [&](TetId x) {
        return contains(mesh, x, face.v[0]) && contains(mesh, x, face.v[1]) && contains(mesh, x, face.v[2]);
    };
    t = kNone;
    if (mesh.tet_alive(face.hint) && has_face(face.hint)) {
        t = face.hint;
    } else {
        const TetId t0 = mesh.find_edge_tet(face.v[0], face.v[1]);
        if (t0 == kNone) return false;
        EdgeRing ring;
        detail::ring_from_tet(mesh, t0, face.v[0], face.v[1], ring);
        for (TetId x : ring.tets)
            if (has_face(x)) {
                t = x;
                break;
            }
    }
    if (t == kNone) return false;
    f = local_face(t);
    return true;
}

}  // namespace

std::vector<TetId> topological_pass(TetMesh& mesh, const std::vector<TetId>& K, const OpContext& ctx,
                                    const TopologicalPassOptions& opt, SpeculativeRounds* spec) {
    TetSet set;
    for (TetId t : K)
        if (t >= 0 && t < mesh.tet_capacity() && mesh.tet_alive(t)) set.insert(t);
    const std::vector<TetId> alive = set.members(mesh);
    const int nt = spec ? resolve_threads(ctx.threads) : 0;
    const std::vector<EdgeItem> edges = collect_edges(mesh, alive, nt);  // Listing 4.2, line 1
    const std::vector<FaceItem> faces = collect_faces(mesh, alive, nt);  // line 2

    if (opt.edge_removal || opt.boundary_edge_removal) {
        EdgeRemovalOptions eopt;
        eopt.max_ring = opt.max_ring;
        eopt.interior = opt.edge_removal;
        eopt.boundary = opt.boundary_edge_removal;
        auto op = [&](TetMesh& m, long i, const OpContext& c) {
            const EdgeItem& e = edges[static_cast<std::size_t>(i)];
            const TetId t = locate_edge(m, e);
            if (t == kNone) return OpOutcome{};  // the edge is gone
            return remove_edge(m, t, e.a, e.b, c, eopt);
        };
        auto region = [&](const TetMesh&, long i, std::vector<VertexId>& r) {
            r.push_back(edges[static_cast<std::size_t>(i)].a);
            r.push_back(edges[static_cast<std::size_t>(i)].b);
        };
        run_operations(mesh, static_cast<long>(edges.size()), ctx, spec, op, region,
                       [&](const OpOutcome& o) { set.update(o); });
    }
    if (opt.face_removal || opt.flip_22) {
        FaceRemovalOptions fopt;
        fopt.flip_23 = opt.face_removal;
        fopt.multi_face = opt.face_removal && opt.multi_face_removal;
        fopt.flip_22 = opt.flip_22;
        fopt.max_faces = opt.max_sandwiched_faces;
        auto op = [&](TetMesh& m, long i, const OpContext& c) {
            TetId t;
            int f;
            if (!locate_face(m, faces[static_cast<std::size_t>(i)], t, f) || m.is_boundary_face(t, f)) return OpOutcome{};
            return remove_face(m, t, f, c, fopt);
        };
        auto region = [&](const TetMesh&, long i, std::vector<VertexId>& r) {
            for (VertexId v : faces[static_cast<std::size_t>(i)].v) r.push_back(v);
        };
        run_operations(mesh, static_cast<long>(faces.size()), ctx, spec, op, region,
                       [&](const OpOutcome& o) { set.update(o); });
    }
    return set.members(mesh);
}

}  // namespace remesh

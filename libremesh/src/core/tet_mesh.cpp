// TetMesh: flat arrays, adjacency, stars/rings, and the journal (§3, §4.2:
// every operation is a transaction over these arrays).
#include <remesh/boundary.hpp>
#include <remesh/error.hpp>
#include <remesh/parallel.hpp>
#include <remesh/predicates.hpp>
#include <remesh/tet_mesh.hpp>

#include "core/bitwise_equal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "core/parallel_util.hpp"

namespace remesh {

namespace {

struct FaceKey {
    std::array<VertexId, 3> v;
    bool operator<(const FaceKey& o) const { return v < o.v; }
    bool operator==(const FaceKey& o) const { return v == o.v; }
};

FaceKey sorted_key(VertexId a, VertexId b, VertexId c) {
    FaceKey k{{a, b, c}};
    std::sort(k.v.begin(), k.v.end());
    return k;
}

// Parity of the permutation taking (0,1,2,3) to p (true = even).
bool even_permutation(std::array<int, 4> p) {
    int swaps = 0;
    for (int i = 0; i < 4; ++i)
        while (p[i] != i) {
            std::swap(p[i], p[p[i]]);
            ++swaps;
        }
    return swaps % 2 == 0;
}

std::string tet_name(TetId t, const TetVertices& v) {
    return "tet " + std::to_string(t) + " (" + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
           std::to_string(v[2]) + " " + std::to_string(v[3]) + ")";
}

}  // namespace

// ---------------------------------------------------------------- build ----

namespace {

// The first pair of tets with the same vertex set, in the order of (sorted
// vertices, handle): a total order, so the pair reported is unique.
void throw_if_duplicate_tets(const TetMesh& m, const MeshData& data, int nt) {
    const long ntets = m.tet_capacity();
    std::vector<std::pair<TetVertices, TetId>> sorted(static_cast<std::size_t>(ntets));
    par::for_chunks(ntets, nt, [&](long begin, long end, long) {
        for (long t = begin; t < end; ++t) {
            sorted[t] = {m.tet(static_cast<TetId>(t)), static_cast<TetId>(t)};
            std::sort(sorted[t].first.begin(), sorted[t].first.end());
        }
    });
    par::sort(sorted, std::less<>(), nt);
    const long n = static_cast<long>(sorted.size());
    const long i = 1 + par::first_index(n - 1, nt, [&](long k) { return sorted[k + 1].first == sorted[k].first; });
    if (i < n)
        throw InvalidMeshError("duplicate tets " + tet_name(sorted[i - 1].second, data.tets[sorted[i - 1].second]) +
                               " and " + tet_name(sorted[i].second, data.tets[sorted[i].second]));
}

}  // namespace

TetMesh TetMesh::from_data(const MeshData& data, BuildReport* report, int threads) {
    BuildReport local;
    BuildReport& rep = report ? *report : local;
    rep = BuildReport{};
    const int nt = resolve_threads(threads);
    const auto nv = static_cast<long>(data.points.size());
    if (nv == 0) throw InvalidMeshError("mesh has no vertices");
    if (data.tets.empty()) throw InvalidMeshError("mesh has no tetrahedra");
    if (!data.tet_labels.empty() && data.tet_labels.size() != data.tets.size())
        throw InvalidMeshError("tet label count does not match tet count");
    if (!data.point_markers.empty() && static_cast<long>(data.point_markers.size()) != nv)
        throw InvalidMeshError("point marker count does not match vertex count");

    // The parallel loops below cannot throw: they record what is wrong, and
    // the smallest bad index is reported, the element a serial scan would
    // have stopped at, so messages do not depend on the thread count.
    TetMesh m;
    m.m_vertices.resize(nv);
    m.m_points.resize(nv);
    const long bad_point = par::first_index(nv, nt, [&](long i) {
        const Vec3& p = data.points[i];
        return !std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z());
    });
    if (bad_point < nv) throw InvalidMeshError("vertex " + std::to_string(bad_point) + " has a non-finite coordinate");
    par::for_chunks(nv, nt, [&](long begin, long end, long) {
        for (long i = begin; i < end; ++i) {
            m.m_points[i] = data.points[i];
            m.m_vertices[i].alive = true;
            if (!data.point_markers.empty()) m.m_vertices[i].data.marker = data.point_markers[i];
        }
    });

    const auto ntets = static_cast<long>(data.tets.size());
    m.m_tets.resize(ntets);
    enum : unsigned char { ok = 0, out_of_range, repeated, degenerate };
    std::vector<unsigned char> status(static_cast<size_t>(ntets), ok);
    std::vector<long> flipped(static_cast<size_t>(par::chunk_count(ntets)), 0);
    par::for_chunks(ntets, nt, [&](long begin, long end, long chunk) {
        long flips = 0;
        for (long t = begin; t < end; ++t) {
            TetVertices v = data.tets[t];
            unsigned char st = ok;
            for (int k = 0; k < 4; ++k)
                if (v[k] < 0 || v[k] >= nv) st = out_of_range;
            for (int i = 0; i < 4 && st == ok; ++i)
                for (int j = i + 1; j < 4; ++j)
                    if (v[i] == v[j]) st = repeated;
            if (st == ok) {
                const int o = orient3d(data.points[v[0]], data.points[v[1]], data.points[v[2]], data.points[v[3]]);
                if (o == 0) st = degenerate;
                if (o < 0) {
                    std::swap(v[0], v[1]);
                    ++flips;
                }
            }
            status[t] = st;
            if (st != ok) continue;
            auto& r = m.m_tets[t];
            r.v = v;
            r.alive = true;
            r.label = data.tet_labels.empty() ? 0 : data.tet_labels[t];
        }
        flipped[chunk] = flips;
    });
    const long bad_tet = par::first_index(ntets, nt, [&](long t) { return status[t] != ok; });
    if (bad_tet < ntets) {
        const std::string name = tet_name(static_cast<TetId>(bad_tet), data.tets[bad_tet]);
        switch (status[bad_tet]) {
            case out_of_range: throw InvalidMeshError(name + " has an out-of-range vertex index");
            case repeated: throw InvalidMeshError(name + " repeats a vertex");
            default: throw InvalidMeshError(name + " is degenerate (zero volume)");
        }
    }
    for (long f : flipped) rep.reoriented_tets += f;
    // Duplicate tets are reported as such, before any other problem of the
    // adjacency (they would otherwise surface as faces shared by 3+ tets).
    // A duplicate always makes build_adjacency fail, so the search for them
    // runs only then, not on every valid mesh.
    try {
        m.build_adjacency(nt);
    } catch (const InvalidMeshError&) {
        throw_if_duplicate_tets(m, data, nt);
        throw;
    }

    // Boundary face markers from the file.
    if (!data.faces.empty()) {
        std::vector<std::pair<FaceKey, std::int32_t>> bfaces;
        for (TetId t = 0; t < m.tet_capacity(); ++t)
            for (int f = 0; f < 4; ++f)
                if (m.m_tets[t].adj[f] < 0) {
                    auto fv = m.face_vertices(t, f);
                    bfaces.push_back({sorted_key(fv[0], fv[1], fv[2]), t * 4 + f});
                }
        std::sort(bfaces.begin(), bfaces.end(), [](auto& x, auto& y) { return x.first < y.first; });
        for (const auto& mf : data.faces) {
            FaceKey k = sorted_key(mf.v[0], mf.v[1], mf.v[2]);
            auto it = std::lower_bound(bfaces.begin(), bfaces.end(), k,
                                       [](const auto& x, const FaceKey& key) { return x.first < key; });
            if (it == bfaces.end() || !(it->first == k)) {
                ++rep.ignored_faces;  // interior or foreign triangle: not a boundary face
                continue;
            }
            m.m_tets[it->second >> 2].marker[it->second & 3] = mf.marker;
        }
    }
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.m_vertices[v].tet == kNone) ++rep.isolated_vertices;
    ClassificationOptions bopt;
    bopt.threads = nt;
    classify_boundary(m, bopt);
    return m;
}

void TetMesh::build_adjacency(int threads) {
    // Sort all faces by their vertex set; pairs are interior faces. Called by
    // from_data only, where every slot is alive: face 4t+f sits at index 4t+f.
    struct F {
        FaceKey key;
        std::int32_t code;
    };
    const long ntets = tet_capacity();
    std::vector<F> faces(static_cast<size_t>(4 * ntets));
    par::for_chunks(ntets, threads, [&](long begin, long end, long) {
        for (long t = begin; t < end; ++t)
            for (int f = 0; f < 4; ++f) {
                auto fv = face_vertices(static_cast<TetId>(t), f);
                faces[4 * t + f] = {sorted_key(fv[0], fv[1], fv[2]), static_cast<std::int32_t>(4 * t + f)};
            }
    });
    // (key, code) is a total order (codes are unique): the order, and so the
    // first bad face reported, is the same for any thread count.
    par::sort(faces, [](const F& a, const F& b) { return a.key < b.key || (a.key == b.key && a.code < b.code); },
              threads);
    auto face_name = [&](const FaceKey& k) {
        return "face (" + std::to_string(k.v[0]) + " " + std::to_string(k.v[1]) + " " + std::to_string(k.v[2]) + ")";
    };
    // One group of equal keys [i, j): glue a pair, or describe what is wrong
    // (empty string: fine). Groups write disjoint adjacency slots.
    auto glue_group = [&](size_t i, size_t j) -> std::string {
        const size_t n = j - i;
        if (n > 2) {
            std::string msg = face_name(faces[i].key) + " is shared by " + std::to_string(n) + " tets:";
            for (size_t k = i; k < j && k < i + 4; ++k) msg += " " + std::to_string(faces[k].code >> 2);
            return msg;
        }
        if (n == 2) {
            const TetId t0 = faces[i].code >> 2, t1 = faces[i + 1].code >> 2;
            const int f0 = faces[i].code & 3, f1 = faces[i + 1].code & 3;
            const auto& v0 = m_tets[t0].v;
            const auto& v1 = m_tets[t1].v;
            if (std::is_permutation(v0.begin(), v0.end(), v1.begin()))
                return "duplicate tets " + tet_name(t0, v0) + " and " + tet_name(t1, v1);
            // Both positively oriented: a conforming pair sees the shared face with
            // opposite induced orientations, i.e. the apexes are on opposite sides.
            auto fv = face_vertices(t0, f0);
            const int s = orient3d(m_points[fv[0]], m_points[fv[1]], m_points[fv[2]], m_points[v1[f1]]);
            if (s <= 0)
                return "fold: " + tet_name(t0, v0) + " and " + tet_name(t1, v1) + " lie on the same side of their shared " +
                       face_name(faces[i].key);
            m_tets[t0].adj[f0] = t1 * 4 + f1;
            m_tets[t1].adj[f1] = t0 * 4 + f0;
        }
        return {};
    };
    // A chunk handles the groups that start inside it (a group may run past
    // its end) and keeps its first problem; the first chunk with one holds
    // the first bad group in sorted order.
    const long nfaces = static_cast<long>(faces.size());
    std::vector<std::string> problem(static_cast<size_t>(par::chunk_count(nfaces)));
    par::for_chunks(nfaces, threads, [&](long begin, long end, long chunk) {
        size_t i = static_cast<size_t>(begin);
        while (i > 0 && i < faces.size() && faces[i].key == faces[i - 1].key) ++i;
        while (i < static_cast<size_t>(end)) {
            size_t j = i + 1;
            while (j < faces.size() && faces[j].key == faces[i].key) ++j;
            std::string msg = glue_group(i, j);
            if (!msg.empty()) {
                problem[chunk] = std::move(msg);
                return;
            }
            i = j;
        }
    });
    for (const std::string& msg : problem)
        if (!msg.empty()) throw InvalidMeshError(msg);
    // First incident tet of each vertex: the smallest handle, as a serial
    // loop over the tets would set.
    for (auto& vr : m_vertices) vr.tet = kNone;
    for (TetId t = 0; t < tet_capacity(); ++t)
        if (m_tets[t].alive)
            for (VertexId v : m_tets[t].v)
                if (m_vertices[v].tet == kNone) m_vertices[v].tet = t;

    // Manifoldness: every vertex's tets form one face-connected fan (stars are
    // walked through adjacency), and every boundary edge has two boundary faces.
    std::vector<int> incident(m_vertices.size(), 0);
    for (TetId t = 0; t < tet_capacity(); ++t)
        if (m_tets[t].alive)
            for (VertexId v : m_tets[t].v) ++incident[v];
    const long nv = vertex_capacity();
    std::vector<int> reachable(static_cast<size_t>(nv), 0);
    par::for_chunks(nv, threads, [&](long begin, long end, long) {
        std::vector<TetId> star;
        for (long v = begin; v < end; ++v) {
            if (m_vertices[v].tet == kNone) continue;
            vertex_star(static_cast<VertexId>(v), star);
            reachable[v] = static_cast<int>(star.size());
        }
    });
    const long bad = par::first_index(nv, threads, [&](long v) { return reachable[v] != incident[v]; });
    if (bad < nv)
        throw InvalidMeshError("non-manifold vertex " + std::to_string(bad) + ": its " + std::to_string(incident[bad]) +
                               " tets form more than one fan (only " + std::to_string(reachable[bad]) +
                               " reachable through faces)");
    std::vector<std::pair<VertexId, VertexId>> bedges;
    for (TetId t = 0; t < tet_capacity(); ++t)
        if (m_tets[t].alive)
            for (int f = 0; f < 4; ++f)
                if (m_tets[t].adj[f] < 0) {
                    auto fv = face_vertices(t, f);
                    for (int e = 0; e < 3; ++e)
                        bedges.emplace_back(std::min(fv[e], fv[(e + 1) % 3]), std::max(fv[e], fv[(e + 1) % 3]));
                }
    std::sort(bedges.begin(), bedges.end());
    for (size_t i = 0; i < bedges.size();) {
        size_t j = i + 1;
        while (j < bedges.size() && bedges[j] == bedges[i]) ++j;
        if (j - i != 2)
            throw InvalidMeshError("non-manifold boundary edge (" + std::to_string(bedges[i].first) + " " +
                                   std::to_string(bedges[i].second) + ") lies on " + std::to_string(j - i) +
                                   " boundary faces");
        i = j;
    }
}

MeshData TetMesh::to_data(std::vector<VertexId>* vertex_map) const {
    MeshData d;
    std::vector<VertexId> map(m_vertices.size(), kNone);
    for (VertexId v = 0; v < vertex_capacity(); ++v)
        if (m_vertices[v].alive) {
            map[v] = static_cast<VertexId>(d.points.size());
            d.points.push_back(m_points[v]);
            d.point_markers.push_back(m_vertices[v].data.marker);
        }
    bool any_label = false, any_marker = false;
    for (TetId t = 0; t < tet_capacity(); ++t)
        if (m_tets[t].alive) {
            const auto& r = m_tets[t];
            d.tets.push_back({map[r.v[0]], map[r.v[1]], map[r.v[2]], map[r.v[3]]});
            d.tet_labels.push_back(r.label);
            any_label |= r.label != 0;
            for (int f = 0; f < 4; ++f)
                if (r.adj[f] < 0) {
                    auto fv = face_vertices(t, f);
                    d.faces.push_back({{map[fv[0]], map[fv[1]], map[fv[2]]}, r.marker[f]});
                    any_marker |= r.marker[f] != 0;
                }
        }
    if (!any_label) d.tet_labels.clear();
    if (!any_marker) d.faces.clear();
    if (std::all_of(d.point_markers.begin(), d.point_markers.end(), [](int x) { return x == 0; }))
        d.point_markers.clear();
    if (vertex_map) *vertex_map = std::move(map);
    return d;
}

// ----------------------------------------------------------- navigation ----

namespace {

/// The tets found so far by a star walk: an open-addressing table on the
/// stack (a linear search of the list made the walk quadratic in the star
/// size, and smoothing walks a star per vertex visit). Stars larger than half
/// the table, which valid meshes hardly have, fall back to the linear search.
class StarMembers {
public:
    explicit StarMembers(const std::vector<TetId>& list) : m_list(list) { m_slot.fill(kNone); }
    /// Inserts t; false if it was already there.
    bool insert(TetId t) {
        if (m_size >= kSlots / 2) {
            if (std::find(m_list.begin(), m_list.end(), t) != m_list.end()) return false;
            return true;
        }
        std::uint32_t h = (static_cast<std::uint32_t>(t) * 2654435761u) >> (32 - kBits);
        for (;; h = (h + 1) & (kSlots - 1)) {
            if (m_slot[h] == t) return false;
            if (m_slot[h] == kNone) break;
        }
        m_slot[h] = t;
        ++m_size;
        return true;
    }

private:
    static constexpr int kBits = 8;
    static constexpr int kSlots = 1 << kBits;
    std::array<TetId, kSlots> m_slot;
    int m_size = 0;
    const std::vector<TetId>& m_list;
};

}  // namespace

void TetMesh::vertex_star(VertexId v, std::vector<TetId>& out) const {
    out.clear();
    const TetId start = m_vertices[v].tet;
    if (start == kNone) return;
    StarMembers members(out);
    members.insert(start);
    out.push_back(start);
    // Breadth-first over the faces that contain v (face f contains v unless f is v's own index).
    for (size_t i = 0; i < out.size(); ++i) {
        const TetId t = out[i];
        const int lv = local_index(t, v);
        for (int f = 0; f < 4; ++f) {
            if (f == lv) continue;
            const std::int32_t code = m_tets[t].adj[f];
            if (code < 0) continue;
            const TetId n = code >> 2;
            if (members.insert(n)) out.push_back(n);
        }
    }
}

void TetMesh::vertex_neighbors(VertexId v, std::vector<VertexId>& out) const {
    std::vector<TetId> star;
    vertex_star(v, star);
    out.clear();
    for (TetId t : star)
        for (VertexId w : m_tets[t].v)
            if (w != v) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
}

TetId TetMesh::find_edge_tet(VertexId a, VertexId b) const {
    if (a < 0 || b < 0 || a >= vertex_capacity() || b >= vertex_capacity() || a == b) return kNone;
    if (!m_vertices[a].alive || !m_vertices[b].alive) return kNone;
    std::vector<TetId> star;
    vertex_star(a, star);
    for (TetId t : star)
        if (local_index(t, b) >= 0) return t;
    return kNone;
}

bool TetMesh::edge_ring(VertexId a, VertexId b, EdgeRing& out) const {
    out.a = a;
    out.b = b;
    out.tets.clear();
    out.ring.clear();
    out.boundary = false;
    const TetId t0 = find_edge_tet(a, b);
    if (t0 == kNone) return false;
    // In tet t with edge ab and the other two vertices {c, d} ordered so that
    // orient(a,b,c,d) > 0, the next tet around ab is across the face abd
    // (opposite c), and the previous one across abc (opposite d).
    auto orient_pair = [&](TetId t, VertexId& c, VertexId& d, int& lc, int& ld) {
        const int la = local_index(t, a), lb = local_index(t, b);
        int o[2], k = 0;
        for (int i = 0; i < 4; ++i)
            if (i != la && i != lb) o[k++] = i;
        if (!even_permutation({la, lb, o[0], o[1]})) std::swap(o[0], o[1]);
        lc = o[0];
        ld = o[1];
        c = m_tets[t].v[lc];
        d = m_tets[t].v[ld];
    };
    // Walk backwards to a boundary face (or all the way round).
    TetId start = t0;
    for (;;) {
        VertexId c, d;
        int lc, ld;
        orient_pair(start, c, d, lc, ld);
        const std::int32_t code = m_tets[start].adj[ld];
        if (code < 0) {
            out.boundary = true;
            break;
        }
        start = code >> 2;
        if (start == t0) break;
    }
    TetId t = start;
    for (;;) {
        VertexId c, d;
        int lc, ld;
        orient_pair(t, c, d, lc, ld);
        out.tets.push_back(t);
        out.ring.push_back(c);
        const std::int32_t code = m_tets[t].adj[lc];
        if (code < 0) {
            out.ring.push_back(d);
            break;
        }
        t = code >> 2;
        if (t == start) break;
        if (out.tets.size() > m_tets.size()) throw std::logic_error("edge_ring: corrupt adjacency");
    }
    return true;
}

double TetMesh::volume(TetId t) const {
    const auto& v = m_tets[t].v;
    const Vec3& a = m_points[v[0]];
    return (m_points[v[1]] - a).cross(m_points[v[2]] - a).dot(m_points[v[3]] - a) / 6.0;
}

double TetMesh::bbox_diagonal() const {
    Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
    for (size_t v = 0; v < m_vertices.size(); ++v)
        if (m_vertices[v].alive) {
            lo = lo.cwiseMin(m_points[v]);
            hi = hi.cwiseMax(m_points[v]);
        }
    return lo.x() <= hi.x() ? (hi - lo).norm() : 0.0;
}

using bitwise::same_bits;
using bitwise::same_data;

bool TetMesh::bit_identical(const TetMesh& o) const {
    if (m_tets.size() != o.m_tets.size() || m_vertices.size() != o.m_vertices.size() ||
        m_free_tets != o.m_free_tets || m_free_vertices != o.m_free_vertices)
        return false;
    for (size_t t = 0; t < m_tets.size(); ++t) {
        const auto &x = m_tets[t], &y = o.m_tets[t];
        if (x.alive != y.alive || x.v != y.v || x.adj != y.adj || x.marker != y.marker || x.label != y.label)
            return false;
    }
    for (size_t v = 0; v < m_vertices.size(); ++v) {
        const auto &x = m_vertices[v], &y = o.m_vertices[v];
        if (x.alive != y.alive || x.tet != y.tet || !same_bits(m_points[v], o.m_points[v]) || !same_data(x.data, y.data))
            return false;
    }
    return true;
}

void TetMesh::assign_state(const TetMesh& src) {
    if (m_depth != 0) throw std::logic_error("TetMesh::assign_state: the journal is open");
    m_tets = src.m_tets;
    m_vertices = src.m_vertices;
    m_points = src.m_points;
    m_free_tets = src.m_free_tets;
    m_free_vertices = src.m_free_vertices;
    m_protect_fixed = src.m_protect_fixed;
    m_protect_frozen_tets = src.m_protect_frozen_tets;
    m_protected_removals = src.m_protected_removals;
}

void TetMesh::assign_changes(const TetMesh& src, const Checkpoint& cp) {
    if (m_depth != 0) throw std::logic_error("TetMesh::assign_changes: the journal is open");
    if (cp.depth < 1 || cp.depth > src.m_depth || cp.position > src.m_log.size())
        throw std::logic_error("TetMesh::assign_changes: the checkpoint is not open");
    // Entries after cp belong to committed changes only (rolled-back inner
    // transactions removed theirs), and every write is journalled while cp is
    // open, so the elements they name are exactly the ones that differ.
    m_tets.resize(src.m_tets.size());
    m_vertices.resize(src.m_vertices.size());
    m_points.resize(src.m_points.size());
    const std::size_t nt = m_tets.size(), nv = m_vertices.size();
    for (std::size_t i = cp.position; i < src.m_log.size(); ++i) {
        const Entry& e = src.m_log[i];
        const auto k = static_cast<std::size_t>(e.index);
        switch (e.op) {
            case Op::tet_saved:
            case Op::tet_pushed:
                if (k < nt) m_tets[k] = src.m_tets[k];
                break;
            case Op::vertex_saved:
            case Op::vertex_pushed:
            case Op::point_saved:
                if (k < nv) {
                    m_vertices[k] = src.m_vertices[k];
                    m_points[k] = src.m_points[k];
                }
                break;
            default: break;
        }
    }
    m_free_tets = src.m_free_tets;
    m_free_vertices = src.m_free_vertices;
    m_protect_fixed = src.m_protect_fixed;
    m_protect_frozen_tets = src.m_protect_frozen_tets;
    m_protected_removals = src.m_protected_removals;
}

// -------------------------------------------------------------- journal ----

void TetMesh::save_tet(TetId t) {
    if (!journaling()) return;
    m_log.push_back({Op::tet_saved, t, static_cast<std::int32_t>(m_saved_tets.size())});
    m_saved_tets.push_back(m_tets[t]);
}

void TetMesh::save_vertex(VertexId v) {
    if (!journaling()) return;
    m_log.push_back({Op::vertex_saved, v, static_cast<std::int32_t>(m_saved_vertices.size())});
    m_saved_vertices.push_back(m_vertices[v]);
}

void TetMesh::save_point(VertexId v) {
    if (!journaling()) return;
    m_log.push_back({Op::point_saved, v, static_cast<std::int32_t>(m_saved_points.size())});
    m_saved_points.push_back(m_points[v]);
}

Checkpoint TetMesh::checkpoint() {
    ++m_depth;
    return {m_log.size(), m_depth};
}

void TetMesh::commit(const Checkpoint& cp) {
    if (cp.depth != m_depth) throw std::logic_error("TetMesh::commit: checkpoints must close innermost first");
    --m_depth;
    if (m_depth == 0) {
        m_log.clear();
        m_saved_tets.clear();
        m_saved_vertices.clear();
        m_saved_points.clear();
    }
}

void TetMesh::rollback_nested(const Checkpoint& cp) {
    if (cp.depth < 1 || cp.depth > m_depth || cp.position > m_log.size())
        throw std::logic_error("TetMesh::rollback_nested: the checkpoint is not open");
    m_depth = cp.depth;  // inner checkpoints hold positions >= cp.position: undone below
    rollback(cp);
}

void TetMesh::rollback(const Checkpoint& cp) {
    if (cp.depth != m_depth) throw std::logic_error("TetMesh::rollback: checkpoints must close innermost first");
    while (m_log.size() > cp.position) {
        const Entry e = m_log.back();
        m_log.pop_back();
        switch (e.op) {
            case Op::tet_saved:
                m_tets[e.index] = m_saved_tets[e.slot];
                m_saved_tets.pop_back();
                break;
            case Op::vertex_saved:
                m_vertices[e.index] = m_saved_vertices[e.slot];
                m_saved_vertices.pop_back();
                break;
            case Op::point_saved:
                m_points[e.index] = m_saved_points[e.slot];
                m_saved_points.pop_back();
                break;
            case Op::tet_pushed: m_tets.pop_back(); break;
            case Op::vertex_pushed:
                m_vertices.pop_back();
                m_points.pop_back();
                break;
            case Op::free_tet_popped: m_free_tets.push_back(e.index); break;
            case Op::free_tet_pushed: m_free_tets.pop_back(); break;
            case Op::free_vertex_popped: m_free_vertices.push_back(e.index); break;
            case Op::free_vertex_pushed: m_free_vertices.pop_back(); break;
            case Op::protected_removed: --m_protected_removals; break;
        }
    }
    --m_depth;
    if (m_depth == 0) {
        m_log.clear();
        m_saved_tets.clear();
        m_saved_vertices.clear();
        m_saved_points.clear();
    }
}

JournalChanges TetMesh::changes_since(const Checkpoint& cp) const {
    if (cp.depth < 1 || cp.depth > m_depth || cp.position > m_log.size())
        throw std::logic_error("TetMesh::changes_since: the checkpoint is not open");
    // The first journal entry of an element after cp holds its state at cp
    // (every write is journalled while a checkpoint is open).
    JournalChanges out;
    std::unordered_map<TetId, std::size_t> tet_seen;
    std::unordered_map<VertexId, std::size_t> vertex_seen;
    std::unordered_set<VertexId> point_seen;
    auto vertex_slot = [&](VertexId v, bool alive) -> JournalChanges::VertexBefore& {
        auto [it, fresh] = vertex_seen.emplace(v, out.vertices.size());
        if (fresh) out.vertices.push_back({v, alive, m_points[v]});
        return out.vertices[it->second];
    };
    for (std::size_t i = cp.position; i < m_log.size(); ++i) {
        const Entry& e = m_log[i];
        switch (e.op) {
            case Op::tet_saved:
                if (tet_seen.emplace(e.index, out.tets.size()).second) {
                    const TetRecord& r = m_saved_tets[e.slot];
                    out.tets.push_back({e.index, r.alive, r.v});
                }
                break;
            case Op::tet_pushed:
                if (tet_seen.emplace(e.index, out.tets.size()).second) out.tets.push_back({e.index, false, {}});
                break;
            case Op::vertex_saved: vertex_slot(e.index, m_saved_vertices[e.slot].alive); break;
            case Op::point_saved: {
                // The vertex record may have been saved first; the first point
                // save still holds the position at cp (positions are saved before writes).
                JournalChanges::VertexBefore& vb = vertex_slot(e.index, m_vertices[e.index].alive);
                if (point_seen.insert(e.index).second) vb.position = m_saved_points[e.slot];
                break;
            }
            case Op::vertex_pushed:
                vertex_slot(e.index, false);
                point_seen.insert(e.index);
                break;
            default: break;
        }
    }
    std::sort(out.tets.begin(), out.tets.end(), [](const auto& a, const auto& b) { return a.tet < b.tet; });
    std::sort(out.vertices.begin(), out.vertices.end(), [](const auto& a, const auto& b) { return a.vertex < b.vertex; });
    return out;
}

// ------------------------------------------------------------- mutation ----

VertexId TetMesh::add_vertex(const Vec3& p, const VertexData& data) {
    VertexId v;
    if (!m_free_vertices.empty()) {
        v = m_free_vertices.back();
        m_free_vertices.pop_back();
        if (journaling()) m_log.push_back({Op::free_vertex_popped, v, 0});
        save_vertex(v);
        save_point(v);
    } else {
        v = vertex_capacity();
        m_vertices.emplace_back();
        m_points.emplace_back();
        if (journaling()) m_log.push_back({Op::vertex_pushed, v, 0});
    }
    m_points[v] = p;
    auto& r = m_vertices[v];
    r.tet = kNone;
    r.data = data;
    r.alive = true;
    return v;
}

void TetMesh::remove_vertex(VertexId v) {
    save_vertex(v);
    m_vertices[v].alive = false;
    m_vertices[v].tet = kNone;
    m_free_vertices.push_back(v);
    if (journaling()) m_log.push_back({Op::free_vertex_pushed, v, 0});
}

void TetMesh::move_vertex(VertexId v, const Vec3& p) {
    save_point(v);
    m_points[v] = p;
}

void TetMesh::set_vertex_data(VertexId v, const VertexData& data) {
    save_vertex(v);
    m_vertices[v].data = data;
}

void TetMesh::set_fixed(VertexId v, bool fixed) {
    save_vertex(v);
    m_vertices[v].data.fixed = fixed;
}

TetId TetMesh::allocate_tet() {
    TetId t;
    if (!m_free_tets.empty()) {
        t = m_free_tets.back();
        m_free_tets.pop_back();
        if (journaling()) m_log.push_back({Op::free_tet_popped, t, 0});
        save_tet(t);
    } else {
        t = tet_capacity();
        m_tets.emplace_back();
        if (journaling()) m_log.push_back({Op::tet_pushed, t, 0});
    }
    return t;
}

void TetMesh::free_tet(TetId t) {
    save_tet(t);
    m_tets[t] = TetRecord{};
    m_free_tets.push_back(t);
    if (journaling()) m_log.push_back({Op::free_tet_pushed, t, 0});
}

void TetMesh::set_adj(TetId t, int f, std::int32_t code) {
    if (m_tets[t].adj[f] == code) return;
    save_tet(t);
    m_tets[t].adj[f] = code;
}

namespace {

/// A face of a cavity: an outer face of an old tet (glued to the outside or
/// on the boundary) or any face of a new tet. Matching them by vertex set
/// tells which new faces are glued to what.
struct CavityFace {
    FaceKey key;
    std::int32_t code;  // old: outside neighbour code (-1 boundary); new: index*4+f
    std::int32_t marker;
    bool is_new;
};

/// How one face of a new tet is glued.
struct Glue {
    std::int32_t new_code;
    std::int32_t other;   // outside neighbour code, other new code, or -1 (boundary)
    bool other_is_new;
    std::int32_t marker;  // for boundary faces
    bool fresh_boundary;  // boundary face that did not exist before
};

struct CavityMatch {
    std::vector<Glue> glue;
    std::vector<const CavityFace*> vanished_boundary;  // old boundary faces no new tet keeps
};

bool in_cavity(const std::vector<TetId>& old_tets, TetId t) {
    return std::find(old_tets.begin(), old_tets.end(), t) != old_tets.end();
}

/// The cavity's faces, sorted by key, old before new.
std::vector<CavityFace> cavity_faces(const TetMesh& m, const std::vector<TetId>& old_tets,
                                     const std::vector<TetVertices>& new_tets) {
    std::vector<CavityFace> faces;
    faces.reserve(old_tets.size() * 2 + new_tets.size() * 4);
    for (TetId t : old_tets)
        for (int f = 0; f < 4; ++f) {
            const TetId n = m.neighbor(t, f);
            if (n != kNone && in_cavity(old_tets, n)) continue;
            const std::int32_t code = n == kNone ? -1 : n * 4 + m.neighbor_face(t, f);
            const auto fv = m.face_vertices(t, f);
            faces.push_back({sorted_key(fv[0], fv[1], fv[2]), code, m.face_marker(t, f), false});
        }
    for (size_t i = 0; i < new_tets.size(); ++i)
        for (int f = 0; f < 4; ++f) {
            const auto& tv = new_tets[i];
            faces.push_back({sorted_key(tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]),
                             static_cast<std::int32_t>(i * 4 + f), 0, true});
        }
    std::sort(faces.begin(), faces.end(), [](const CavityFace& a, const CavityFace& b) {
        return a.key < b.key || (a.key == b.key && a.is_new < b.is_new);
    });
    return faces;
}

/// A face the new tets create (inside the cavity or on a new boundary) must
/// not already be a face of a tet outside the cavity: gluing only by the
/// cavity's faces would leave that face shared by three tets. Geometrically
/// valid operations never do this; on a mesh whose surface a motion folded
/// through itself they can.
bool face_outside_cavity(const TetMesh& m, const FaceKey& k, const std::vector<TetId>& old_tets,
                         std::vector<TetId>& scratch) {
    const VertexId a = k.v[0];
    if (a < 0 || a >= m.vertex_capacity() || m.vertex_tet(a) == kNone) return false;
    m.vertex_star(a, scratch);
    for (TetId t : scratch) {
        if (in_cavity(old_tets, t)) continue;
        int hits = 0;
        for (VertexId x : m.tet(t)) hits += (x == k.v[1] || x == k.v[2]);
        if (hits == 2) return true;
    }
    return false;
}

/// Matches the sorted cavity faces: every old outer face covered once, every
/// new face glued to an outer face, another new face or the boundary.
/// @throws std::logic_error (mesh untouched) when the new tets do not fill
///         the cavity exactly.
CavityMatch match_cavity(const TetMesh& m, const std::vector<CavityFace>& faces, const std::vector<TetId>& old_tets) {
    CavityMatch match;
    match.glue.reserve(faces.size());
    std::vector<TetId> scratch;
    auto check_fresh = [&](const FaceKey& k) {
        if (face_outside_cavity(m, k, old_tets, scratch))
            throw std::logic_error("replace_tets: a new face already exists outside the cavity");
    };
    for (size_t i = 0; i < faces.size();) {
        size_t j = i + 1;
        while (j < faces.size() && faces[j].key == faces[i].key) ++j;
        const size_t n = j - i;
        const CavityFace& x = faces[i];
        if (n == 1 && !x.is_new) {
            if (x.code >= 0) throw std::logic_error("replace_tets: new tets leave a cavity face uncovered");
            match.vanished_boundary.push_back(&x);
        } else if (n == 1) {
            check_fresh(x.key);
            match.glue.push_back({x.code, -1, false, 0, true});
        } else if (n == 2 && !x.is_new && faces[i + 1].is_new) {
            match.glue.push_back({faces[i + 1].code, x.code, false, x.marker, false});
        } else if (n == 2 && x.is_new && faces[i + 1].is_new) {
            check_fresh(x.key);
            match.glue.push_back({x.code, faces[i + 1].code, true, 0, false});
            match.glue.push_back({faces[i + 1].code, x.code, true, 0, false});
        } else {
            throw std::logic_error("replace_tets: a face is covered more than twice");
        }
        i = j;
    }
    return match;
}

/// The marker of a new boundary face (2-2 flip, boundary edge removal): that
/// of a vanished boundary face sharing an edge with it, else 0.
std::int32_t inherited_marker(const std::array<VertexId, 3>& fv, const std::vector<const CavityFace*>& vanished) {
    for (const CavityFace* vb : vanished) {
        int shared = 0;
        for (VertexId a : fv) shared += std::count(vb->key.v.begin(), vb->key.v.end(), a) > 0;
        if (shared >= 2) return vb->marker;
    }
    return 0;
}

}  // namespace

void TetMesh::note_protected_removals(const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets) {
    if (!m_protect_fixed || !journaling()) return;
    auto kept = [&](VertexId x) {
        return std::any_of(new_tets.begin(), new_tets.end(),
                           [&](const TetVertices& n) { return std::find(n.begin(), n.end(), x) != n.end(); });
    };
    for (TetId t : old_tets) {
        const auto& v = m_tets[t].v;
        const bool frozen = m_protect_frozen_tets && std::all_of(v.begin(), v.end(), [&](VertexId x) { return m_vertices[x].data.fixed; });
        // A fixed vertex that no new tet keeps would leave the mesh.
        const bool drops_fixed = std::any_of(v.begin(), v.end(), [&](VertexId x) { return m_vertices[x].data.fixed && !kept(x); });
        if (frozen || drops_fixed) {
            m_log.push_back({Op::protected_removed, t, 0});
            ++m_protected_removals;
        }
    }
}

void TetMesh::repoint_vertices(std::vector<VertexId>& touched, const std::vector<TetId>& created) {
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    for (VertexId v : touched) {
        const TetId cur = m_vertices[v].tet;
        if (cur != kNone && m_tets[cur].alive && local_index(cur, v) >= 0) continue;
        TetId found = kNone;
        for (TetId t : created)
            if (local_index(t, v) >= 0) {
                found = t;
                break;
            }
        save_vertex(v);
        m_vertices[v].tet = found;
    }
}

void TetMesh::replace_tets(const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                           std::vector<TetId>* created) {
    const std::vector<CavityFace> faces = cavity_faces(*this, old_tets, new_tets);
    note_protected_removals(old_tets, new_tets);
    const CavityMatch match = match_cavity(*this, faces, old_tets);  // validated before the mesh changes

    const std::int32_t label = old_tets.empty() ? 0 : m_tets[old_tets.front()].label;
    std::vector<VertexId> touched;
    for (TetId t : old_tets)
        for (VertexId v : m_tets[t].v) touched.push_back(v);
    for (TetId t : old_tets) free_tet(t);
    std::vector<TetId> ids(new_tets.size());
    for (size_t i = 0; i < new_tets.size(); ++i) {
        ids[i] = allocate_tet();
        auto& r = m_tets[ids[i]];
        r.v = new_tets[i];
        r.adj = {-1, -1, -1, -1};
        r.marker = {0, 0, 0, 0};
        r.label = label;
        r.alive = true;
        for (VertexId v : r.v) touched.push_back(v);
    }
    for (const Glue& g : match.glue) {
        const TetId t = ids[g.new_code >> 2];
        const int f = g.new_code & 3;
        if (g.other_is_new) {
            m_tets[t].adj[f] = ids[g.other >> 2] * 4 + (g.other & 3);
        } else if (g.other >= 0) {
            m_tets[t].adj[f] = g.other;
            set_adj(g.other >> 2, g.other & 3, t * 4 + f);
        } else {
            m_tets[t].marker[f] = g.fresh_boundary ? inherited_marker(face_vertices(t, f), match.vanished_boundary) : g.marker;
        }
    }
    repoint_vertices(touched, ids);
    if (created) *created = std::move(ids);
}

}  // namespace remesh

// Replayable net change of a transaction (mesh_patch.hpp).
#include "core/mesh_patch.hpp"

#include "core/bitwise_equal.hpp"

#include <algorithm>

namespace remesh {

using bitwise::same_bits;
using bitwise::same_data;

void MeshPatch::clear() {
    m_tets.clear();
    m_new_tets.clear();
    m_new_vertices.clear();
    m_changed.clear();
    m_points.clear();
    m_vertices.clear();
    m_replayable = true;
}

void MeshPatch::record(const TetMesh& m, const Checkpoint& cp) {
    using Op = TetMesh::Op;
    clear();
    // The first journal entry of an element after cp holds its state at cp
    // (every write is journalled while a checkpoint is open; entries of
    // rolled-back inner transactions are gone).
    m_scratch.clear();
    for (std::size_t i = cp.position; i < m.m_log.size(); ++i) {
        const TetMesh::Entry& e = m.m_log[i];
        if (e.op == Op::tet_saved || e.op == Op::tet_pushed) m_scratch.push_back({e.index, i});
        else if (e.op == Op::protected_removed) m_replayable = false;
    }
    std::sort(m_scratch.begin(), m_scratch.end());  // (handle, position): first writes first
    for (std::size_t k = 0; k < m_scratch.size(); ++k) {
        if (k > 0 && m_scratch[k].first == m_scratch[k - 1].first) continue;
        const TetMesh::Entry& e = m.m_log[m_scratch[k].second];
        TetChange c;
        c.id = e.index;
        c.before = e.op == Op::tet_saved ? m.m_saved_tets[static_cast<std::size_t>(e.slot)] : TetMesh::TetRecord{};
        c.after = m.m_tets[static_cast<std::size_t>(e.index)];
        m_tets.push_back(c);
        if (!c.before.alive && c.after.alive) m_new_tets.push_back({c.id, kNone});
    }
    // Vertices: the record and the position are journalled separately.
    m_scratch.clear();
    for (std::size_t i = cp.position; i < m.m_log.size(); ++i) {
        const TetMesh::Entry& e = m.m_log[i];
        if (e.op == Op::vertex_saved || e.op == Op::point_saved || e.op == Op::vertex_pushed)
            m_scratch.push_back({e.index, i});
    }
    std::sort(m_scratch.begin(), m_scratch.end());
    for (std::size_t k = 0; k < m_scratch.size();) {
        const VertexId v = m_scratch[k].first;
        const auto vi = static_cast<std::size_t>(v);
        bool have_record = false, have_point = false;
        VertexChange c;
        c.id = v;
        for (; k < m_scratch.size() && m_scratch[k].first == v; ++k) {
            const TetMesh::Entry& e = m.m_log[m_scratch[k].second];
            if (e.op == Op::vertex_pushed) {  // created after cp: first entry of its slot
                if (!have_record) c.before = TetMesh::VertexRecord{};
                if (!have_point) c.point_before = Vec3::Zero();
                have_record = have_point = true;
            } else if (e.op == Op::vertex_saved && !have_record) {
                c.before = m.m_saved_vertices[static_cast<std::size_t>(e.slot)];
                have_record = true;
            } else if (e.op == Op::point_saved && !have_point) {
                c.point_before = m.m_saved_points[static_cast<std::size_t>(e.slot)];
                have_point = true;
            }
        }
        if (!have_record) c.before = m.m_vertices[vi];
        if (!have_point) c.point_before = m.m_points[vi];
        c.after = m.m_vertices[vi];
        c.point_after = m.m_points[vi];
        m_changed.push_back(c);
        if (!c.before.alive && c.after.alive) m_new_vertices.push_back({v, kNone});
    }
    // The neighbourhood the change rewrites (vertices()) and the positions it
    // relies on (matches()).
    for (const TetChange& c : m_tets) {
        const bool rewritten = c.before.alive && c.after.alive && c.before.v != c.after.v;
        if (c.before.alive && (!c.after.alive || rewritten))
            m_vertices.insert(m_vertices.end(), c.before.v.begin(), c.before.v.end());
        if (c.after.alive && (!c.before.alive || rewritten))
            for (VertexId v : c.after.v) {
                const VertexChange* vc = find_vertex(v);
                if (!vc || vc->before.alive) m_vertices.push_back(v);
            }
    }
    for (const VertexChange& c : m_changed)
        if (c.before.alive) m_vertices.push_back(c.id);
    std::sort(m_vertices.begin(), m_vertices.end());
    m_vertices.erase(std::unique(m_vertices.begin(), m_vertices.end()), m_vertices.end());
    for (VertexId v : m_vertices)
        if (!find_vertex(v)) m_points.push_back({v, m.m_points[static_cast<std::size_t>(v)]});
}

const MeshPatch::TetChange* MeshPatch::find_tet(TetId t) const {
    auto it = std::lower_bound(m_tets.begin(), m_tets.end(), t, [](const TetChange& c, TetId x) { return c.id < x; });
    return it != m_tets.end() && it->id == t ? &*it : nullptr;
}

const MeshPatch::VertexChange* MeshPatch::find_vertex(VertexId v) const {
    auto it = std::lower_bound(m_changed.begin(), m_changed.end(), v,
                               [](const VertexChange& c, VertexId x) { return c.id < x; });
    return it != m_changed.end() && it->id == v ? &*it : nullptr;
}

namespace {
template <class Id>
Id mapped(const std::vector<std::pair<Id, Id>>& map, Id x) {
    if (x < 0 || map.empty() || x < map.front().first || x > map.back().first) return x;
    auto it = std::lower_bound(map.begin(), map.end(), x, [](const std::pair<Id, Id>& p, Id y) { return p.first < y; });
    return it != map.end() && it->first == x ? it->second : x;
}
}  // namespace

TetId MeshPatch::map_tet(TetId t) const { return mapped(m_new_tets, t); }

VertexId MeshPatch::map_vertex(VertexId v) const { return mapped(m_new_vertices, v); }

TetId MeshPatch::tet_handle(TetId recorded) const {
    const TetChange* c = find_tet(recorded);
    if (!c) return recorded;
    return c->after.alive ? map_tet(recorded) : kNone;
}

bool MeshPatch::tet_existed(TetId recorded) const {
    const TetChange* c = find_tet(recorded);
    return !c || c->before.alive;
}

bool MeshPatch::matches(const TetMesh& t) const {
    for (const TetChange& c : m_tets) {
        if (!c.before.alive) continue;
        if (c.id >= t.tet_capacity()) return false;
        const TetMesh::TetRecord& r = t.m_tets[static_cast<std::size_t>(c.id)];
        if (!r.alive || r.v != c.before.v || r.adj != c.before.adj || r.marker != c.before.marker ||
            r.label != c.before.label)
            return false;
    }
    for (const VertexChange& c : m_changed) {
        if (!c.before.alive) continue;
        if (c.id >= t.vertex_capacity()) return false;
        const TetMesh::VertexRecord& r = t.m_vertices[static_cast<std::size_t>(c.id)];
        if (!r.alive || r.tet != c.before.tet || !same_data(r.data, c.before.data) ||
            !same_bits(t.m_points[static_cast<std::size_t>(c.id)], c.point_before))
            return false;
    }
    for (const PointRead& p : m_points)
        if (p.id >= t.vertex_capacity() || !t.m_vertices[static_cast<std::size_t>(p.id)].alive ||
            !same_bits(t.m_points[static_cast<std::size_t>(p.id)], p.point))
            return false;
    return true;
}

void MeshPatch::apply(TetMesh& t) {
    // 1. Vertices the change created, in ascending recorded handle.
    for (auto& [id, target] : m_new_vertices) {
        const VertexChange& c = *find_vertex(id);
        target = t.add_vertex(c.point_after, c.after.data);
    }
    // 2. Tet slots: the removed ones are freed first, so that the created
    //    ones reuse them as replace_tets does; then allocations in ascending
    //    recorded handle. Slots alive before and after keep their handle.
    for (const TetChange& c : m_tets)
        if (c.before.alive && !c.after.alive) t.free_tet(c.id);
    for (auto& [id, target] : m_new_tets) target = t.allocate_tet();
    // 3. Tet records, with every handle translated (allocate_tet journalled
    //    the reused slots; slots alive before are saved here).
    for (const TetChange& c : m_tets) {
        if (!c.after.alive) continue;
        TetMesh::TetRecord r = c.after;
        for (int k = 0; k < 4; ++k) {
            r.v[k] = map_vertex(r.v[k]);
            if (r.adj[k] >= 0) r.adj[k] = map_tet(r.adj[k] >> 2) * 4 + (r.adj[k] & 3);
        }
        if (c.before.alive) t.save_tet(c.id);
        t.m_tets[static_cast<std::size_t>(map_tet(c.id))] = r;
    }
    // 4. Vertex records and positions.
    for (const VertexChange& c : m_changed) {
        if (c.before.alive && !c.after.alive) {
            t.remove_vertex(c.id);
            continue;
        }
        if (!c.after.alive) continue;  // created and removed again by the change
        TetMesh::VertexRecord r = c.after;
        r.tet = map_tet(r.tet);
        const auto i = static_cast<std::size_t>(map_vertex(c.id));
        if (c.before.alive) {  // add_vertex journalled the created ones
            t.save_vertex(c.id);
            if (!same_bits(t.m_points[i], c.point_after)) t.save_point(c.id);
        }
        t.m_vertices[i] = r;
        t.m_points[i] = c.point_after;
    }
}

}  // namespace remesh

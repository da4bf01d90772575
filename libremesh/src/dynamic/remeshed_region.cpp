#include "dynamic/remeshed_region.hpp"

#include <algorithm>
#include <cstring>
#include <set>
#include <unordered_set>

namespace remesh {

namespace {

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

TetVertices sorted(TetVertices v) {
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace

RemeshedRegion find_remeshed_region(const TetMesh& mesh, const JournalChanges& ch) {
    RemeshedRegion r;
    std::unordered_set<VertexId> moved;  // alive now, and new or at another position
    for (const auto& vb : ch.vertices) {
        if (vb.alive) r.old_positions.emplace(vb.vertex, vb.position);
        if (!mesh.vertex_alive(vb.vertex)) continue;
        if (!vb.alive || !same_bits(vb.position, mesh.point(vb.vertex))) moved.insert(vb.vertex);
    }
    // A vertex that existed at the start and moved: its old star changed too.
    auto moved_at_start = [&](VertexId v) {
        auto it = r.old_positions.find(v);
        return it != r.old_positions.end() && (!mesh.vertex_alive(v) || moved.count(v));
    };
    std::unordered_map<TetId, const JournalChanges::TetBefore*> touched;
    for (const auto& tb : ch.tets) touched.emplace(tb.tet, &tb);

    std::set<TetId> old_set, new_set;  // ordered: deterministic output
    for (const auto& tb : ch.tets) {
        const bool alive_now = mesh.tet_alive(tb.tet);
        const bool same = tb.alive && alive_now && tb.v == mesh.tet(tb.tet);
        if (tb.alive) {
            bool changed = !same;
            for (VertexId v : tb.v) changed = changed || moved_at_start(v);
            if (changed) old_set.insert(tb.tet);
        }
        if (alive_now) {
            bool changed = !same;
            for (VertexId v : mesh.tet(tb.tet)) changed = changed || moved.count(v) > 0;
            if (changed) new_set.insert(tb.tet);
        }
    }
    std::vector<TetId> star;
    for (VertexId v : moved) {
        mesh.vertex_star(v, star);
        for (TetId t : star)
            if (!touched.count(t)) {  // unchanged slot: same tet at the start, old vertex position
                old_set.insert(t);
                new_set.insert(t);
            }
    }
    std::set<TetVertices> old_keys;
    for (TetId t : old_set) {
        auto it = touched.find(t);
        const TetVertices v = it == touched.end() ? mesh.tet(t) : it->second->v;
        r.old_handles.push_back(t);
        r.old_tets.push_back(v);
        old_keys.insert(sorted(v));
    }
    for (TetId t : new_set) {
        r.new_tets.push_back(t);
        r.new_created.push_back(old_keys.count(sorted(mesh.tet(t))) ? 0 : 1);
    }
    r.moved_vertices.assign(moved.begin(), moved.end());
    std::sort(r.moved_vertices.begin(), r.moved_vertices.end());
    return r;
}

}  // namespace remesh

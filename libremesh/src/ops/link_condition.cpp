#include "ops/link_condition.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace remesh {

namespace {

constexpr VertexId kVirtual = -2;  // the vertex at infinity closing the boundary

using Edge = std::uint64_t;
Edge edge_key(VertexId x, VertexId y) {
    if (x > y) std::swap(x, y);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y);
}
using Tri = std::array<VertexId, 3>;
Tri tri_key(VertexId x, VertexId y, VertexId z) {
    Tri t{x, y, z};
    std::sort(t.begin(), t.end());
    return t;
}

struct Link {
    std::vector<VertexId> vertices;
    std::vector<Edge> edges;
    std::vector<Tri> triangles;
    void add_triangle(VertexId x, VertexId y, VertexId z) {
        vertices.insert(vertices.end(), {x, y, z});
        edges.insert(edges.end(), {edge_key(x, y), edge_key(y, z), edge_key(x, z)});
        triangles.push_back(tri_key(x, y, z));
    }
    void finish() {
        for (auto* v : {&vertices}) {
            std::sort(v->begin(), v->end());
            v->erase(std::unique(v->begin(), v->end()), v->end());
        }
        std::sort(edges.begin(), edges.end());
        edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
        std::sort(triangles.begin(), triangles.end());
        triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
    }
};

// Link of v: the face opposite v in each incident tet, plus a virtual
// triangle (ω, x, y) for each boundary face (v, x, y).
Link vertex_link(const TetMesh& m, VertexId v) {
    Link l;
    std::vector<TetId> star;
    m.vertex_star(v, star);
    for (TetId t : star) {
        const int lv = m.local_index(t, v);
        auto f = m.face_vertices(t, lv);
        l.add_triangle(f[0], f[1], f[2]);
        for (int k = 0; k < 4; ++k) {
            if (k == lv || !m.is_boundary_face(t, k)) continue;
            auto b = m.face_vertices(t, k);
            VertexId others[2];
            int n = 0;
            for (VertexId w : b)
                if (w != v) others[n++] = w;
            l.add_triangle(kVirtual, others[0], others[1]);
        }
    }
    l.finish();
    return l;
}

template <class T>
std::vector<T> intersect(const std::vector<T>& x, const std::vector<T>& y) {
    std::vector<T> out;
    std::set_intersection(x.begin(), x.end(), y.begin(), y.end(), std::back_inserter(out));
    return out;
}

}  // namespace

bool link_condition_holds(const TetMesh& m, VertexId a, VertexId b) {
    EdgeRing ring;
    if (!m.edge_ring(a, b, ring)) return false;
    // lk(ab): the ring polygon; a boundary edge's open ring is closed through ω.
    std::vector<VertexId> lv(ring.ring.begin(), ring.ring.end());
    std::vector<Edge> le;
    const size_t n = ring.ring.size();
    for (size_t i = 0; i + 1 < n; ++i) le.push_back(edge_key(ring.ring[i], ring.ring[i + 1]));
    if (ring.boundary) {
        lv.push_back(kVirtual);
        le.push_back(edge_key(kVirtual, ring.ring.front()));
        le.push_back(edge_key(kVirtual, ring.ring.back()));
    } else {
        le.push_back(edge_key(ring.ring.back(), ring.ring.front()));
    }
    std::sort(lv.begin(), lv.end());
    std::sort(le.begin(), le.end());
    const Link la = vertex_link(m, a), lb = vertex_link(m, b);
    if (intersect(la.vertices, lb.vertices) != lv) return false;
    if (intersect(la.edges, lb.edges) != le) return false;
    return intersect(la.triangles, lb.triangles).empty();
}

}  // namespace remesh

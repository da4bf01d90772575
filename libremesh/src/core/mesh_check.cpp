// The mesh consistency checker. Deliberately independent of the code paths it
// checks: it recomputes face matching from scratch instead of trusting adj.
#include <remesh/mesh_check.hpp>
#include <remesh/predicates.hpp>

#include <algorithm>
#include <string>

namespace remesh {

std::string CheckReport::to_string() const {
    std::string s;
    for (const auto& p : problems) s += p + "\n";
    return s;
}

namespace {
std::string tet_str(const TetMesh& m, TetId t) {
    const auto& v = m.tet(t);
    return "tet " + std::to_string(t) + " (" + std::to_string(v[0]) + " " + std::to_string(v[1]) + " " +
           std::to_string(v[2]) + " " + std::to_string(v[3]) + ")";
}
}  // namespace

CheckReport check_mesh(const TetMesh& m, int max_problems) {
    CheckReport rep;
    auto add = [&](const std::string& s) {
        if (static_cast<int>(rep.problems.size()) < max_problems) rep.problems.push_back(s);
    };
    const int nv = m.vertex_capacity();
    std::vector<int> incident(nv, 0);
    long dead_tets = 0, dead_vertices = 0;
    for (VertexId v = 0; v < nv; ++v) dead_vertices += !m.vertex_alive(v);
    struct F {
        std::array<VertexId, 3> key;
        std::int32_t code;
    };
    std::vector<F> faces;
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) {
            ++dead_tets;
            continue;
        }
        const auto& tv = m.tet(t);
        bool bad_index = false;
        for (VertexId v : tv)
            if (v < 0 || v >= nv || !m.vertex_alive(v)) bad_index = true;
        if (bad_index) {
            add(tet_str(m, t) + " references a dead or out-of-range vertex");
            continue;
        }
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j)
                if (tv[i] == tv[j]) add(tet_str(m, t) + " repeats a vertex");
        const int o = orient3d(m.point(tv[0]), m.point(tv[1]), m.point(tv[2]), m.point(tv[3]));
        if (o <= 0) add(tet_str(m, t) + (o == 0 ? " is degenerate" : " is inverted"));
        for (VertexId v : tv) ++incident[v];
        for (int f = 0; f < 4; ++f) {
            auto fv = m.face_vertices(t, f);
            std::sort(fv.begin(), fv.end());
            faces.push_back({fv, t * 4 + f});
            const TetId n = m.neighbor(t, f);
            if (n == kNone) continue;
            if (n < 0 || n >= m.tet_capacity() || !m.tet_alive(n)) {
                add(tet_str(m, t) + " face " + std::to_string(f) + " points to a dead tet " + std::to_string(n));
                continue;
            }
            const int nf = m.neighbor_face(t, f);
            if (m.neighbor(n, nf) != t || m.neighbor_face(n, nf) != f)
                add(tet_str(m, t) + " face " + std::to_string(f) + " adjacency is not symmetric with " + tet_str(m, n));
            auto nfv = m.face_vertices(n, nf);
            std::sort(nfv.begin(), nfv.end());
            if (nfv != fv) {
                add(tet_str(m, t) + " face " + std::to_string(f) + " does not match its neighbour " + tet_str(m, n));
                continue;
            }
            // Opposite induced orientations: n's apex on the outer side of t's face.
            auto ofv = m.face_vertices(t, f);
            if (orient3d(m.point(ofv[0]), m.point(ofv[1]), m.point(ofv[2]), m.point(m.tet(n)[nf])) <= 0)
                add("fold between " + tet_str(m, t) + " and " + tet_str(m, n));
        }
    }
    if (dead_tets != m.tet_capacity() - m.num_tets()) add("tet free list does not match dead tet slots");
    if (dead_vertices != m.vertex_capacity() - m.num_vertices()) add("vertex free list does not match dead vertex slots");

    // Conformity: each face appears at most twice, twice means glued.
    std::sort(faces.begin(), faces.end(), [](const F& a, const F& b) { return a.key < b.key; });
    std::vector<std::pair<VertexId, VertexId>> bedges;
    for (size_t i = 0; i < faces.size();) {
        size_t j = i + 1;
        while (j < faces.size() && faces[j].key == faces[i].key) ++j;
        const auto& k = faces[i].key;
        const std::string fname =
            "face (" + std::to_string(k[0]) + " " + std::to_string(k[1]) + " " + std::to_string(k[2]) + ")";
        if (j - i > 2) add(fname + " is shared by " + std::to_string(j - i) + " tets");
        if (j - i == 2) {
            const TetId t0 = faces[i].code >> 2, t1 = faces[i + 1].code >> 2;
            if (m.neighbor(t0, faces[i].code & 3) != t1) add(fname + " is shared by two tets that are not glued");
        }
        if (j - i == 1) {
            const TetId t = faces[i].code >> 2;
            if (!m.is_boundary_face(t, faces[i].code & 3)) {
                // Its adjacency claims a neighbour that does not have this face: reported above.
            } else {
                for (int e = 0; e < 3; ++e)
                    bedges.emplace_back(k[e], k[(e + 1) % 3]);
            }
        }
        i = j;
    }
    for (auto& e : bedges)
        if (e.first > e.second) std::swap(e.first, e.second);
    std::sort(bedges.begin(), bedges.end());
    for (size_t i = 0; i < bedges.size();) {
        size_t j = i + 1;
        while (j < bedges.size() && bedges[j] == bedges[i]) ++j;
        if (j - i != 2)
            add("boundary edge (" + std::to_string(bedges[i].first) + " " + std::to_string(bedges[i].second) +
                ") lies on " + std::to_string(j - i) + " boundary faces");
        i = j;
    }

    // Vertex -> tet pointers and single fans.
    std::vector<TetId> star;
    for (VertexId v = 0; v < nv; ++v) {
        if (!m.vertex_alive(v)) continue;
        const TetId t = m.vertex_tet(v);
        if (incident[v] == 0) {
            if (t != kNone) add("isolated vertex " + std::to_string(v) + " points to tet " + std::to_string(t));
            continue;
        }
        if (t == kNone || t >= m.tet_capacity() || !m.tet_alive(t) || m.local_index(t, v) < 0) {
            add("vertex " + std::to_string(v) + " has a stale incident-tet pointer");
            continue;
        }
        m.vertex_star(v, star);
        if (static_cast<int>(star.size()) != incident[v])
            add("vertex " + std::to_string(v) + " star has " + std::to_string(star.size()) + " tets, but " +
                std::to_string(incident[v]) + " tets use it");
        bool on_boundary = false;
        for (TetId s : star)
            for (int f = 0; f < 4; ++f)
                if (m.tet(s)[f] != v && m.is_boundary_face(s, f)) on_boundary = true;
        if (on_boundary != m.is_boundary_vertex(v))
            add("vertex " + std::to_string(v) + (on_boundary ? " lies on the boundary but is classified interior"
                                                            : " is interior but classified as boundary"));
    }
    return rep;
}

}  // namespace remesh

// Boundary classification, §3.2.4 (facet / segment / corner) and §3.2.5
// (per-vertex quadrics of the original boundary faces).
#include <remesh/boundary.hpp>
#include <remesh/parallel.hpp>
#include <remesh/predicates.hpp>

#include "core/parallel_util.hpp"
#include "core/feature_edges.hpp"
#include "core/spec_text.hpp"

#include <algorithm>
#include <cmath>

namespace remesh {

namespace {

struct BFace {
    TetId t;
    int f;
    std::array<VertexId, 3> v;
    Vec3 normal;  // unit outward normal (zero for a degenerate face)
    int marker;
};

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

bool coplanar_faces(const TetMesh& m, const BFace& x, const BFace& y, double tol) {
    const Vec3& a = m.point(x.v[0]);
    const Vec3& b = m.point(x.v[1]);
    const Vec3& c = m.point(x.v[2]);
    bool exact = true;
    for (VertexId w : y.v)
        if (orient3d(a, b, c, m.point(w)) != 0) {
            exact = false;
            break;
        }
    if (exact) return true;
    if (tol <= 0) return false;
    // Outward normals of adjacent faces of a flat region agree; sin of the angle.
    return x.normal.dot(y.normal) > 0 && x.normal.cross(y.normal).norm() < tol;
}

bool nearly_collinear(const Vec3& p, const Vec3& v, const Vec3& q, double tol) {
    if (collinear(p, v, q)) return (p - v).dot(q - v) < 0;  // v between p and q
    if (tol <= 0) return false;
    const Vec3 d1 = (v - p).normalized(), d2 = (q - v).normalized();
    return d1.dot(d2) > 0 && d1.cross(d2).norm() < tol;
}

// §3.2.4: group the boundary faces at v into planar regions (same marker,
// coplanar); one region = facet, two meeting along a straight ridge through
// v = segment, anything else = corner.
VertexKind kind_from_faces(const TetMesh& mesh, VertexId v, const std::vector<const BFace*>& at_v,
                           const ClassificationOptions& opt, Vec3& dir) {
    if (at_v.empty()) return VertexKind::interior;
    std::vector<int> reps, group_of(at_v.size(), -1);
    for (size_t i = 0; i < at_v.size(); ++i) {
        const BFace& x = *at_v[i];
        for (size_t g = 0; g < reps.size(); ++g) {
            const BFace& r = *at_v[reps[g]];
            if ((!opt.respect_markers || r.marker == x.marker) && coplanar_faces(mesh, r, x, opt.coplanar_tolerance)) {
                group_of[i] = static_cast<int>(g);
                break;
            }
        }
        if (group_of[i] < 0) {
            group_of[i] = static_cast<int>(reps.size());
            reps.push_back(static_cast<int>(i));
        }
    }
    if (reps.size() == 1) {
        dir = at_v[reps[0]]->normal;
        return VertexKind::facet;
    }
    if (reps.size() != 2) return VertexKind::corner;
    // Ridge edges at v: boundary edges (v,w) whose two faces lie in different groups.
    std::vector<VertexId> ridge;
    for (size_t i = 0; i < at_v.size(); ++i)
        for (VertexId w : at_v[i]->v) {
            if (w == v) continue;
            for (size_t k = i + 1; k < at_v.size(); ++k) {
                const auto& fv = at_v[k]->v;
                if (std::find(fv.begin(), fv.end(), w) != fv.end() && group_of[i] != group_of[k]) ridge.push_back(w);
            }
        }
    if (ridge.size() == 2 &&
        nearly_collinear(mesh.point(ridge[0]), mesh.point(v), mesh.point(ridge[1]), opt.coplanar_tolerance)) {
        dir = (mesh.point(ridge[1]) - mesh.point(ridge[0])).normalized();
        return VertexKind::segment;
    }
    return VertexKind::corner;
}

// Do the boundary faces x and y (sharing an edge) meet at a feature edge:
// folding by more than the feature angle, or a marker border?
bool feature_between(const TetMesh& mesh, const BFace& x, const BFace& y, const ClassificationOptions& opt,
                     double cos_feature) {
    const bool marker_border = opt.respect_markers && x.marker != y.marker;
    const bool smooth = coplanar_faces(mesh, x, y, opt.coplanar_tolerance) || x.normal.dot(y.normal) >= cos_feature;
    return marker_border || !smooth;
}

// Feature classification (ClassificationOptions::feature_angle): each
// boundary edge (v, w) at v has exactly two boundary faces at v (the boundary
// is manifold, TetMesh::from_data); it is a feature edge when they fold by
// more than the feature angle or carry different markers. Returns the kind
// from the number of feature edges; `features` receives that number.
VertexKind kind_from_features(const TetMesh& mesh, VertexId v, const std::vector<const BFace*>& at_v,
                              const ClassificationOptions& opt, Vec3& dir, int& features) {
    features = 0;
    if (at_v.empty()) return VertexKind::interior;
    const double cos_feature = std::cos(opt.feature_angle * M_PI / 180.0);
    std::vector<VertexId> feature_ends;
    Vec3 normal_sum = Vec3::Zero();
    for (size_t i = 0; i < at_v.size(); ++i) {
        normal_sum += at_v[i]->normal;
        for (VertexId w : at_v[i]->v) {
            if (w == v) continue;
            for (size_t k = i + 1; k < at_v.size(); ++k) {
                const auto& fv = at_v[k]->v;
                if (std::find(fv.begin(), fv.end(), w) == fv.end()) continue;
                if (feature_between(mesh, *at_v[i], *at_v[k], opt, cos_feature)) feature_ends.push_back(w);
            }
        }
    }
    features = static_cast<int>(feature_ends.size());
    if (features == 0) {
        const double len = normal_sum.norm();
        dir = len > 0 ? Vec3(normal_sum / len) : at_v[0]->normal;
        return VertexKind::facet;
    }
    // A vertex inside a straight feature line slides along it (the line is
    // kept exactly). One where the line bends by less than the feature angle
    // is a segment vertex too, with no direction: it may slide along the
    // feature line of the reference, which the hausdorff mode's feature test
    // bounds (ops/surface_bound.hpp), since the surface alone does not show
    // where a feature is (a marker border on a flat face). Where the line
    // turns by more, the vertex is a corner of it (as Mmg's ridge points
    // whose ridge turns sharply): two creases meeting at a sharp angle there.
    if (features != 2) return VertexKind::corner;
    const Vec3& a = mesh.point(feature_ends[0]);
    const Vec3& b = mesh.point(feature_ends[1]);
    const Vec3& x = mesh.point(v);
    if (nearly_collinear(a, x, b, opt.coplanar_tolerance)) {
        dir = (b - a).normalized();
        return VertexKind::segment;
    }
    if ((x - a).normalized().dot((b - x).normalized()) < cos_feature) return VertexKind::corner;
    dir = Vec3::Zero();
    return VertexKind::segment;
}

VertexKind classify_faces(const TetMesh& mesh, VertexId v, const std::vector<const BFace*>& at_v,
                          const ClassificationOptions& opt, Vec3& dir, int& features) {
    features = 0;
    if (opt.feature_angle > 0) return kind_from_features(mesh, v, at_v, opt, dir, features);
    return kind_from_faces(mesh, v, at_v, opt, dir);
}

}  // namespace

const char* boundary_mode_name(BoundaryMode m) {
    switch (m) {
        case BoundaryMode::fixed: return "fixed";
        case BoundaryMode::constrained: return "constrained";
        case BoundaryMode::quadric: return "quadric";
        case BoundaryMode::hausdorff: return "hausdorff";
    }
    return "?";
}

BoundaryMode parse_boundary_mode(const std::string& name) {
    static constexpr BoundaryMode all[] = {BoundaryMode::fixed, BoundaryMode::constrained, BoundaryMode::quadric,
                                           BoundaryMode::hausdorff};
    return spec::choice(name, all, boundary_mode_name, "boundary mode");
}

Quadric triangle_plane_quadric(const Vec3& a, const Vec3& b, const Vec3& c) {
    Quadric q;
    const Vec3 n = unit_normal(a, b, c);
    const double delta = -n.dot(a);
    q.A = n * n.transpose();
    q.b = delta * n;
    q.c = delta * delta;
    return q;
}

bool boundary_faces_coplanar(const TetMesh& mesh, TetId t0, int f0, TetId t1, int f1, double tol) {
    auto make = [&](TetId t, int f) {
        auto v = mesh.face_vertices(t, f);
        return BFace{t, f, v, unit_normal(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])), mesh.face_marker(t, f)};
    };
    return coplanar_faces(mesh, make(t0, f0), make(t1, f1), tol);
}

BoundaryClassification classify_boundary(TetMesh& mesh, const ClassificationOptions& opt) {
    BoundaryClassification out;
    // Collect boundary faces per vertex (CSR layout).
    std::vector<BFace> faces;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f)
            if (mesh.is_boundary_face(t, f)) {
                auto v = mesh.face_vertices(t, f);
                faces.push_back({t, f, v, unit_normal(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])),
                                 mesh.face_marker(t, f)});
            }
    }
    out.boundary_faces = static_cast<long>(faces.size());
    const int nv = mesh.vertex_capacity();
    std::vector<int> start(nv + 1, 0);
    for (const auto& bf : faces)
        for (VertexId v : bf.v) ++start[v + 1];
    for (int i = 0; i < nv; ++i) start[i + 1] += start[i];
    std::vector<int> incident(start[nv]);
    {
        std::vector<int> fill(start.begin(), start.end() - 1);
        for (int i = 0; i < static_cast<int>(faces.size()); ++i)
            for (VertexId v : faces[i].v) incident[fill[v]++] = i;
    }

    // Each vertex's classification reads only the (fixed) boundary faces, so
    // vertices are classified in parallel into `result`; the mesh is written
    // afterwards, serially and in handle order (set_vertex_data journals).
    std::vector<VertexData> result(static_cast<size_t>(nv));
    std::vector<int> features_at(static_cast<size_t>(nv), 0);
    par::for_chunks(nv, resolve_threads(opt.threads), [&](long begin, long end, long) {
        std::vector<const BFace*> at_v;
        for (long i = begin; i < end; ++i) {
            const auto v = static_cast<VertexId>(i);
            if (!mesh.vertex_alive(v)) continue;
            VertexData& d = result[static_cast<size_t>(v)];
            d = mesh.vertex_data(v);
            d.dir = Vec3::Zero();
            d.quadric = Quadric{};
            d.home = mesh.point(v);
            at_v.clear();
            for (int k = start[v]; k < start[v + 1]; ++k) at_v.push_back(&faces[incident[k]]);
            for (const BFace* x : at_v)
                d.quadric += triangle_plane_quadric(mesh.point(x->v[0]), mesh.point(x->v[1]), mesh.point(x->v[2]));
            d.kind = classify_faces(mesh, v, at_v, opt, d.dir, features_at[static_cast<size_t>(v)]);
        }
    });
    for (VertexId v = 0; v < nv; ++v) {
        if (!mesh.vertex_alive(v)) continue;
        const VertexData& d = result[static_cast<size_t>(v)];
        switch (d.kind) {
            case VertexKind::interior: break;
            case VertexKind::facet: ++out.facet_vertices; break;
            case VertexKind::segment: ++out.segment_vertices; break;
            default: ++out.corner_vertices; break;
        }
        out.boundary_vertices += d.kind != VertexKind::interior;
        out.feature_edges += features_at[static_cast<size_t>(v)];
        mesh.set_vertex_data(v, d);
    }
    out.feature_edges /= 2;  // each feature edge was counted at both ends
    return out;
}

VertexKind classify_vertex(const TetMesh& mesh, VertexId v, Vec3& dir, const ClassificationOptions& opt) {
    std::vector<TetId> star;
    mesh.vertex_star(v, star);
    std::vector<BFace> faces;
    for (TetId t : star)
        for (int f = 0; f < 4; ++f)
            if (mesh.tet(t)[f] != v && mesh.is_boundary_face(t, f)) {
                auto fv = mesh.face_vertices(t, f);
                faces.push_back({t, f, fv, unit_normal(mesh.point(fv[0]), mesh.point(fv[1]), mesh.point(fv[2])),
                                 mesh.face_marker(t, f)});
            }
    std::vector<const BFace*> at_v;
    for (const auto& f : faces) at_v.push_back(&f);
    dir = Vec3::Zero();
    int features = 0;
    return classify_faces(mesh, v, at_v, opt, dir, features);
}

}  // namespace remesh

namespace remesh {

std::vector<std::array<VertexId, 2>> feature_edges(const TetMesh& mesh, const ClassificationOptions& opt) {
    std::vector<std::array<VertexId, 2>> out;
    if (!(opt.feature_angle > 0)) return out;
    const double cos_feature = std::cos(opt.feature_angle * M_PI / 180.0);
    // Each boundary edge with its faces, sorted by edge: the boundary is
    // manifold (TetMesh::from_data), so an edge has exactly two.
    struct EdgeFace {
        std::array<VertexId, 2> edge;
        BFace face;
    };
    std::vector<EdgeFace> edges;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f) {
            if (!mesh.is_boundary_face(t, f)) continue;
            const auto v = mesh.face_vertices(t, f);
            const BFace face{t, f, v, unit_normal(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])), mesh.face_marker(t, f)};
            for (int k = 0; k < 3; ++k)
                edges.push_back({{std::min(v[k], v[(k + 1) % 3]), std::max(v[k], v[(k + 1) % 3])}, face});
        }
    }
    std::sort(edges.begin(), edges.end(), [](const EdgeFace& a, const EdgeFace& b) { return a.edge < b.edge; });
    for (size_t i = 0; i + 1 < edges.size(); ++i)
        if (edges[i].edge == edges[i + 1].edge) {
            if (feature_between(mesh, edges[i].face, edges[i + 1].face, opt, cos_feature)) out.push_back(edges[i].edge);
            ++i;
        }
    return out;
}

}  // namespace remesh

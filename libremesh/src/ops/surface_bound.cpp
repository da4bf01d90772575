// The two-sided distance test of a boundary change (surface_bound.hpp).
#include "ops/surface_bound.hpp"

#include "geometry/segment_cover.hpp"
#include "geometry/triangle_cover.hpp"

#include <algorithm>
#include <limits>

namespace remesh {

namespace {

void collect_faces(const TetMesh& mesh, const std::vector<TetId>& tets, std::vector<PatchFace>& out) {
    for (TetId t : tets) {
        if (!mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f) {
            if (!mesh.is_boundary_face(t, f)) continue;
            const auto v = mesh.face_vertices(t, f);
            PatchFace p{v, {mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])}};
            std::sort(p.key.begin(), p.key.end());
            out.push_back(p);
        }
    }
}

bool same_face(const PatchFace& a, const PatchFace& b) {
    if (a.key != b.key) return false;
    // Same vertices; the positions of each must agree too (smoothing moves one).
    for (const Vec3& x : a.corners)
        if (std::find(b.corners.begin(), b.corners.end(), x) == b.corners.end()) return false;
    return true;
}

bool contains(const std::vector<PatchFace>& faces, const PatchFace& f) {
    return std::any_of(faces.begin(), faces.end(), [&](const PatchFace& g) { return same_face(f, g); });
}

// The unchanged boundary faces at the vertices of the changed faces (R of
// surface_bound.hpp): the neighbours that may cover the input near the patch's rim.
std::vector<Triangle3> ring_faces(const TetMesh& mesh, const std::vector<PatchFace>& removed,
                                  const std::vector<PatchFace>& added) {
    std::vector<VertexId> vertices;
    for (const PatchFace& f : removed) vertices.insert(vertices.end(), f.key.begin(), f.key.end());
    for (const PatchFace& f : added) vertices.insert(vertices.end(), f.key.begin(), f.key.end());
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::vector<TetId> tets, star;
    for (VertexId v : vertices) {
        if (!mesh.vertex_alive(v)) continue;
        mesh.vertex_star(v, star);
        tets.insert(tets.end(), star.begin(), star.end());
    }
    std::sort(tets.begin(), tets.end());
    tets.erase(std::unique(tets.begin(), tets.end()), tets.end());
    std::vector<PatchFace> around;
    collect_faces(mesh, tets, around);
    std::vector<Triangle3> out;
    for (const PatchFace& f : around)
        if (!contains(added, f)) out.push_back(f.corners);
    return out;
}

struct BoxRange {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -Vec3::Constant(std::numeric_limits<double>::infinity());
    void add(const Triangle3& t) {
        for (const Vec3& x : t) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    }
};

// (1): every new face within eps of the reference surface.
bool new_faces_near_reference(const std::vector<PatchFace>& added, const SurfaceBound& bound, const CoverOptions& cover) {
    std::vector<int> ids;
    std::vector<Triangle3> pieces;
    for (const PatchFace& f : added) {
        BoxRange box;
        box.add(f.corners);
        ids.clear();
        bound.reference->triangles_in_box(box.lo - Vec3::Constant(cover.eps), box.hi + Vec3::Constant(cover.eps), ids);
        pieces.clear();
        for (int i : ids) pieces.push_back(bound.reference->triangle(i));
        if (!triangle_within(f.corners, pieces, cover)) return false;
    }
    return true;
}

// (2): the reference surface near the removed faces within eps of the new
// faces and their unchanged neighbours.
bool reference_near_new_faces(const TetMesh& mesh, const std::vector<PatchFace>& removed,
                              const std::vector<PatchFace>& added, const SurfaceBound& bound, CoverOptions cover) {
    if (removed.empty()) return true;  // no point of the reference lost its cover
    std::vector<Triangle3> old_faces, pieces = ring_faces(mesh, removed, added);
    // The reference triangles near each removed face (a triangle outside
    // every face's box grown by eps has no point within eps of F_old).
    std::vector<int> ids;
    for (const PatchFace& f : removed) {
        old_faces.push_back(f.corners);
        BoxRange box;
        box.add(f.corners);
        bound.reference->triangles_in_box(box.lo - Vec3::Constant(cover.eps), box.hi + Vec3::Constant(cover.eps), ids);
    }
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (const PatchFace& f : added) pieces.push_back(f.corners);
    cover.relevant = &old_faces;
    for (int i : ids)
        if (!triangle_within(bound.reference->triangle(i), pieces, cover)) return false;
    return true;
}

}  // namespace

SurfaceSnapshot surface_snapshot(const TetMesh& mesh, const std::vector<TetId>& before, const OpContext& ctx) {
    SurfaceSnapshot s;
    if (ctx.surface_bound) collect_faces(mesh, before, s.faces);
    return s;
}

bool surface_bound_holds(const TetMesh& mesh, const std::vector<TetId>& after, const SurfaceSnapshot& before,
                         const OpContext& ctx) {
    if (!ctx.surface_bound) return true;
    std::vector<PatchFace> now;
    collect_faces(mesh, after, now);
    std::vector<PatchFace> removed, added;
    for (const PatchFace& f : before.faces)
        if (!contains(now, f)) removed.push_back(f);
    for (const PatchFace& f : now)
        if (!contains(before.faces, f)) added.push_back(f);
    if (removed.empty() && added.empty()) return true;
    const SurfaceBound& bound = *ctx.surface_bound;
    CoverOptions cover;
    cover.eps = bound.eps * (1.0 - 1e-6);
    cover.max_depth = bound.max_depth;
    return new_faces_near_reference(added, bound, cover) && reference_near_new_faces(mesh, removed, added, bound, cover);
}

namespace {

SegmentCoverOptions line_cover(const SurfaceBound& bound) {
    SegmentCoverOptions cover;
    cover.eps = bound.eps * (1.0 - 1e-6);
    return cover;
}

// The reference's feature segments that meet the box of `chain` grown by eps.
std::vector<Segment3> reference_lines_near(const std::vector<Segment3>& chain, const CurveDistance& lines, double eps) {
    BoxRange box;
    for (const Segment3& s : chain) box.add({s[0], s[1], s[1]});
    std::vector<int> ids;
    lines.segments_in_box(box.lo - Vec3::Constant(eps), box.hi + Vec3::Constant(eps), ids);
    std::vector<Segment3> out;
    out.reserve(ids.size());
    for (int i : ids) out.push_back(lines.segment(i));
    return out;
}

// Within ε of the reference's feature lines (feature_lines_hold's test 1).
bool near_feature_lines(const Segment3& e, const SurfaceBound& bound) {
    const SegmentCoverOptions cover = line_cover(bound);
    return segment_within(e, reference_lines_near({e}, *bound.features, cover.eps), cover);
}

// v's boundary neighbours on a feature (segment or corner vertices) other
// than `exclude`, in increasing order (so that nothing depends on the
// star's order).
std::vector<VertexId> feature_vertices_around(const TetMesh& mesh, VertexId v, const std::vector<TetId>& star,
                                              VertexId exclude) {
    std::vector<VertexId> found;
    for (TetId t : star) {
        const TetVertices& tv = mesh.tet(t);
        for (int f = 0; f < 4; ++f) {
            if (tv[f] == v || !mesh.is_boundary_face(t, f)) continue;
            for (VertexId w : mesh.face_vertices(t, f)) {
                if (w == v || w == exclude) continue;
                const VertexKind k = mesh.vertex_data(w).kind;
                if (k == VertexKind::segment || k == VertexKind::corner) found.push_back(w);
            }
        }
    }
    std::sort(found.begin(), found.end());
    found.erase(std::unique(found.begin(), found.end()), found.end());
    return found;
}

}  // namespace

bool feature_lines_hold(const std::vector<Segment3>& before, const std::vector<Segment3>& after,
                        const std::vector<Segment3>& ring, const OpContext& ctx) {
    if (!ctx.surface_bound || !ctx.surface_bound->features) return true;
    const SurfaceBound& bound = *ctx.surface_bound;
    SegmentCoverOptions cover = line_cover(bound);
    // (1)
    const std::vector<Segment3> near_after = reference_lines_near(after, *bound.features, cover.eps);
    for (const Segment3& s : after)
        if (!segment_within(s, near_after, cover)) return false;
    // (2)
    std::vector<Segment3> pieces = after;
    pieces.insert(pieces.end(), ring.begin(), ring.end());
    cover.relevant = &before;
    for (const Segment3& s : reference_lines_near(before, *bound.features, cover.eps))
        if (!segment_within(s, pieces, cover)) return false;
    return true;
}

bool feature_neighbors(const TetMesh& mesh, VertexId v, const std::vector<TetId>& star, const SurfaceBound* bound,
                       VertexId& a, VertexId& b) {
    std::vector<VertexId> found = feature_vertices_around(mesh, v, star, kNone);
    if (found.size() > 2 && bound && bound->features) {
        std::vector<VertexId> kept;
        for (VertexId w : found)
            if (near_feature_lines({mesh.point(v), mesh.point(w)}, *bound)) kept.push_back(w);
        found.swap(kept);
    }
    if (found.size() != 2) return false;
    a = found[0];
    b = found[1];
    return true;
}

void feature_ring(const TetMesh& mesh, VertexId e, VertexId exclude, const SurfaceBound* bound,
                  std::vector<Segment3>& out) {
    if (!bound || !bound->features) return;
    std::vector<TetId> star;
    mesh.vertex_star(e, star);
    const VertexKind kind = mesh.vertex_data(e).kind;
    if (kind == VertexKind::segment) {
        VertexId a = kNone, b = kNone;
        if (!feature_neighbors(mesh, e, star, bound, a, b)) return;
        for (VertexId w : {a, b})
            if (w != exclude) out.push_back({mesh.point(e), mesh.point(w)});
        return;
    }
    if (kind != VertexKind::corner) return;
    for (VertexId w : feature_vertices_around(mesh, e, star, exclude)) {
        const Segment3 edge{mesh.point(e), mesh.point(w)};
        if (near_feature_lines(edge, *bound)) out.push_back(edge);
    }
}

}  // namespace remesh

// The two-sided distance test of a boundary change (surface_bound.hpp).
#include "ops/surface_bound.hpp"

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

}  // namespace remesh

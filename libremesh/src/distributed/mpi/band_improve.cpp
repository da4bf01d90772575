// Later rounds: the band around the old interfaces (band_improve.hpp).
#include "distributed/mpi/band_improve.hpp"

#include "distributed/mpi/pinch_repair.hpp"

#include <algorithm>
#include <array>
#include <map>

namespace remesh::mpi {

namespace {

using FaceKey = std::array<VertexId, 3>;

FaceKey tet_face(const TetVertices& t, int f) { return {t[kFaceVertex[f][0]], t[kFaceVertex[f][1]], t[kFaceVertex[f][2]]}; }

FaceKey sorted(FaceKey f) {
    std::sort(f.begin(), f.end());
    return f;
}

// The band's tets as a part of their own: each face it shares with the rest
// of the part, or with another rank, is an interface face to freeze.
MeshPart band_part(const MeshPart& part, const std::vector<std::uint8_t>& band, std::vector<VertexId>& to_part) {
    const MeshData& m = part.mesh;
    std::map<FaceKey, int> tets_at;  // face -> number of the part's tets at it
    for (const TetVertices& t : m.tets)
        for (int f = 0; f < 4; ++f) ++tets_at[sorted(tet_face(t, f))];
    std::map<FaceKey, int> at_rank;  // the part's own interface faces
    for (std::size_t k = 0; k < part.interface_faces.size(); ++k) at_rank[sorted(part.interface_faces[k])] = part.interface_parts[k];
    std::map<FaceKey, int> marker;
    for (const MarkedFace& f : m.faces) marker[sorted(f.v)] = f.marker;
    MeshPart sub;
    std::vector<VertexId> local(m.points.size(), kNone);
    auto use = [&](VertexId v) {
        if (local[static_cast<std::size_t>(v)] == kNone) {
            local[static_cast<std::size_t>(v)] = static_cast<VertexId>(sub.mesh.points.size());
            sub.mesh.points.push_back(m.points[static_cast<std::size_t>(v)]);
            if (!m.point_markers.empty()) sub.mesh.point_markers.push_back(m.point_markers[static_cast<std::size_t>(v)]);
            sub.global_ids.push_back(part.global_ids[static_cast<std::size_t>(v)]);
            if (!part.fixed.empty()) sub.fixed.push_back(part.fixed[static_cast<std::size_t>(v)]);
            to_part.push_back(v);
        }
        return local[static_cast<std::size_t>(v)];
    };
    std::map<FaceKey, int> band_at;  // face -> band tets at it
    for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (band[t])
            for (int f = 0; f < 4; ++f) ++band_at[sorted(tet_face(m.tets[t], f))];
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        if (!band[t]) continue;
        const TetVertices& tv = m.tets[t];
        sub.mesh.tets.push_back({use(tv[0]), use(tv[1]), use(tv[2]), use(tv[3])});
        if (!m.tet_labels.empty()) sub.mesh.tet_labels.push_back(m.tet_labels[t]);
        for (int f = 0; f < 4; ++f) {
            const FaceKey face = tet_face(tv, f), key = sorted(face);
            const FaceKey in_sub{local[static_cast<std::size_t>(face[0])], local[static_cast<std::size_t>(face[1])],
                                 local[static_cast<std::size_t>(face[2])]};
            if (band_at[key] == 2) continue;  // inside the band
            const auto r = at_rank.find(key);
            if (tets_at[key] == 2 || r != at_rank.end()) {  // the rest of the part, or another rank
                sub.interface_faces.push_back(in_sub);
                sub.interface_parts.push_back(r == at_rank.end() ? -1 : r->second);
            } else if (const auto mk = marker.find(key); mk != marker.end()) {
                sub.mesh.faces.push_back(MarkedFace{in_sub, mk->second});
            }
        }
    }
    return sub;
}

// The part with its band replaced by the improved sub-mesh. The sub-mesh's
// frozen vertices keep their part vertex (found through to_part by their
// position in the sub-mesh before, i.e. by global id); its other vertices
// replace the band's inner ones.
void stitch(MeshPart& part, const std::vector<std::uint8_t>& band, const MeshPart& sub) {
    const MeshData& m = part.mesh;
    MeshPart out;
    std::vector<VertexId> local(m.points.size(), kNone);
    std::map<std::int64_t, VertexId> by_id;
    auto keep = [&](VertexId v) {
        if (local[static_cast<std::size_t>(v)] == kNone) {
            local[static_cast<std::size_t>(v)] = static_cast<VertexId>(out.mesh.points.size());
            out.mesh.points.push_back(m.points[static_cast<std::size_t>(v)]);
            if (!m.point_markers.empty()) out.mesh.point_markers.push_back(m.point_markers[static_cast<std::size_t>(v)]);
            out.global_ids.push_back(part.global_ids[static_cast<std::size_t>(v)]);
            if (!part.fixed.empty()) out.fixed.push_back(part.fixed[static_cast<std::size_t>(v)]);
            by_id.emplace(part.global_ids[static_cast<std::size_t>(v)], local[static_cast<std::size_t>(v)]);
        }
        return local[static_cast<std::size_t>(v)];
    };
    std::map<FaceKey, int> marker;
    for (const MarkedFace& f : m.faces) marker[sorted(f.v)] = f.marker;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        if (band[t]) continue;
        const TetVertices& tv = m.tets[t];
        const TetVertices nt{keep(tv[0]), keep(tv[1]), keep(tv[2]), keep(tv[3])};
        out.mesh.tets.push_back(nt);
        if (!m.tet_labels.empty()) out.mesh.tet_labels.push_back(m.tet_labels[t]);
        for (int f = 0; f < 4; ++f)
            if (const auto mk = marker.find(sorted(tet_face(tv, f))); mk != marker.end())
                out.mesh.faces.push_back(MarkedFace{tet_face(nt, f), mk->second});
    }
    std::vector<VertexId> from_sub(sub.mesh.points.size());
    for (std::size_t i = 0; i < sub.mesh.points.size(); ++i) {
        const auto it = sub.global_ids[i] == kNoGlobalId ? by_id.end() : by_id.find(sub.global_ids[i]);
        if (it != by_id.end()) {
            from_sub[i] = it->second;
            continue;
        }
        from_sub[i] = static_cast<VertexId>(out.mesh.points.size());
        out.mesh.points.push_back(sub.mesh.points[i]);
        if (!m.point_markers.empty()) out.mesh.point_markers.push_back(sub.mesh.point_markers.empty() ? 0 : sub.mesh.point_markers[i]);
        out.global_ids.push_back(sub.global_ids[i]);
        if (!part.fixed.empty()) out.fixed.push_back(sub.fixed.empty() ? 0 : sub.fixed[i]);
    }
    for (std::size_t t = 0; t < sub.mesh.tets.size(); ++t) {
        const TetVertices& tv = sub.mesh.tets[t];
        out.mesh.tets.push_back({from_sub[static_cast<std::size_t>(tv[0])], from_sub[static_cast<std::size_t>(tv[1])],
                                 from_sub[static_cast<std::size_t>(tv[2])], from_sub[static_cast<std::size_t>(tv[3])]});
        if (!m.tet_labels.empty()) out.mesh.tet_labels.push_back(sub.mesh.tet_labels.empty() ? 0 : sub.mesh.tet_labels[t]);
    }
    for (const MarkedFace& f : sub.mesh.faces)
        out.mesh.faces.push_back(MarkedFace{{from_sub[static_cast<std::size_t>(f.v[0])], from_sub[static_cast<std::size_t>(f.v[1])],
                                             from_sub[static_cast<std::size_t>(f.v[2])]}, f.marker});
    part = std::move(out);
}

}  // namespace

std::vector<std::uint8_t> tets_near(const MeshData& mesh, std::vector<std::uint8_t> seeds, int rings) {
    std::vector<std::uint8_t> near(mesh.tets.size(), 0);
    for (int ring = 0; ring < rings; ++ring) {
        for (std::size_t t = 0; t < mesh.tets.size(); ++t)
            for (VertexId v : mesh.tets[t])
                if (seeds[static_cast<std::size_t>(v)]) near[t] = 1;
        for (std::size_t t = 0; t < mesh.tets.size(); ++t)
            if (near[t])
                for (VertexId v : mesh.tets[t]) seeds[static_cast<std::size_t>(v)] = 1;
    }
    return near;
}

long improve_band(MeshPart& part, const std::vector<std::uint8_t>& tags, int rings, const ImproveOptions& options,
                  const Logger& log) {
    std::vector<std::uint8_t> band = tets_near(part.mesh, tags, rings);
    // The band must not pinch along an edge (a TetMesh could not hold it):
    // its smaller arcs stay out of it, frozen.
    for (int pass = 0; pass < 20; ++pass) {
        MeshData tets;
        std::vector<std::size_t> index;
        for (std::size_t t = 0; t < band.size(); ++t)
            if (band[t]) {
                tets.tets.push_back(part.mesh.tets[t]);
                index.push_back(t);
            }
        const auto arcs = edge_pinched_arcs(tets);
        if (arcs.empty()) break;
        for (const auto& arc : arcs)
            for (std::size_t i : arc) band[index[i]] = 0;
    }
    const long n = static_cast<long>(std::count(band.begin(), band.end(), std::uint8_t{1}));
    if (n == 0) return 0;
    std::vector<VertexId> to_part;
    MeshPart sub = band_part(part, band, to_part);
    improve_part(sub, options, log);
    stitch(part, band, sub);
    return n;
}

}  // namespace remesh::mpi

// Splitting the vertices where a part pinches (pinched_vertices.hpp).
#include "distributed/pinched_vertices.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <numeric>

namespace remesh {

namespace {

using FaceKey = std::array<VertexId, 3>;

FaceKey sorted(FaceKey f) {
    std::sort(f.begin(), f.end());
    return f;
}

FaceKey tet_face(const TetVertices& t, int f) { return {t[kFaceVertex[f][0]], t[kFaceVertex[f][1]], t[kFaceVertex[f][2]]}; }

// Union-find over tet corners (slot 4t+i: vertex i of tet t).
struct Corners {
    std::vector<int> parent;
    explicit Corners(std::size_t tets) : parent(4 * tets) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[static_cast<std::size_t>(x)] != x) x = parent[static_cast<std::size_t>(x)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
        return x;
    }
    void join(int a, int b) {
        a = find(a);
        b = find(b);
        if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
};

int corner(const TetVertices& t, std::size_t tet, VertexId v) {
    for (int i = 0; i < 4; ++i)
        if (t[i] == v) return static_cast<int>(4 * tet) + i;
    return -1;
}

}  // namespace

UnpinchedMesh unpinch(MeshData part) {
    const std::size_t nt = part.tets.size();
    // Every tet face once, sorted by its vertices (a flat array: a part has
    // millions of faces, and a map node per face would dwarf the part).
    std::vector<std::pair<FaceKey, std::uint32_t>> faces;  // (sorted vertices, 4t+f)
    faces.reserve(4 * nt);
    for (std::size_t t = 0; t < nt; ++t)
        for (int f = 0; f < 4; ++f) faces.emplace_back(sorted(tet_face(part.tets[t], f)), static_cast<std::uint32_t>(4 * t + f));
    std::sort(faces.begin(), faces.end());
    // Two tets sharing a face are in one fan of each of its three vertices.
    Corners corners(nt);
    for (std::size_t i = 0; i + 1 < faces.size(); ++i) {
        if (faces[i].first != faces[i + 1].first) continue;
        const std::size_t a = faces[i].second / 4, b = faces[i + 1].second / 4;
        for (VertexId v : faces[i].first) corners.join(corner(part.tets[a], a, v), corner(part.tets[b], b, v));
    }
    auto owner = [&](const FaceKey& k) -> long {  // a tet of the part bounding face k, or -1
        const auto it = std::lower_bound(faces.begin(), faces.end(), std::make_pair(k, std::uint32_t{0}));
        return it != faces.end() && it->first == k ? static_cast<long>(it->second / 4) : -1;
    };
    // The fan of each corner: the first fan a vertex meets keeps it, every
    // other fan gets a copy.
    UnpinchedMesh out;
    out.original.resize(part.points.size());
    std::iota(out.original.begin(), out.original.end(), 0);
    std::vector<int> first_fan(part.points.size(), -1);
    // Most parts do not pinch: then the mesh is moved, not copied.
    bool pinched = false;
    for (std::size_t t = 0; t < nt && !pinched; ++t)
        for (int i = 0; i < 4 && !pinched; ++i) {
            const VertexId v = part.tets[t][i];
            const int fan = corners.find(static_cast<int>(4 * t) + i);
            if (first_fan[static_cast<std::size_t>(v)] < 0) first_fan[static_cast<std::size_t>(v)] = fan;
            pinched = first_fan[static_cast<std::size_t>(v)] != fan;
        }
    if (!pinched) {
        out.mesh = std::move(part);
        return out;
    }
    std::fill(first_fan.begin(), first_fan.end(), -1);
    out.mesh = part;
    std::map<int, VertexId> copy_of_fan;
    for (std::size_t t = 0; t < nt; ++t)
        for (int i = 0; i < 4; ++i) {
            const VertexId v = part.tets[t][i];
            const int fan = corners.find(static_cast<int>(4 * t) + i);
            if (first_fan[static_cast<std::size_t>(v)] < 0) first_fan[static_cast<std::size_t>(v)] = fan;
            if (first_fan[static_cast<std::size_t>(v)] == fan) continue;
            auto [it, added] = copy_of_fan.emplace(fan, static_cast<VertexId>(out.mesh.points.size()));
            if (added) {
                out.mesh.points.push_back(part.points[static_cast<std::size_t>(v)]);
                if (!part.point_markers.empty()) out.mesh.point_markers.push_back(part.point_markers[static_cast<std::size_t>(v)]);
                out.original.push_back(v);
            }
            out.mesh.tets[t][i] = it->second;
        }
    if (copy_of_fan.empty()) return out;
    // Faces name the vertices of the tet they bound.
    for (MarkedFace& f : out.mesh.faces) {
        const long t = owner(sorted(f.v));
        if (t < 0) continue;
        const TetVertices& before = part.tets[static_cast<std::size_t>(t)];
        const TetVertices& after = out.mesh.tets[static_cast<std::size_t>(t)];
        for (VertexId& v : f.v)
            for (int i = 0; i < 4; ++i)
                if (before[i] == v) {
                    v = after[i];
                    break;
                }
    }
    return out;
}

}  // namespace remesh

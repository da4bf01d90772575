// improve_part: the static schedule on one part of a distributed mesh, its
// interface faces frozen (distributed/frozen_interface.hpp).
#include <remesh/error.hpp>
#include <remesh/mesh_part.hpp>

#include "distributed/frozen_interface.hpp"
#include "schedule/improve_hooks.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <string>

namespace remesh {

namespace {

using FaceKey = std::array<VertexId, 3>;

FaceKey sorted(std::array<VertexId, 3> f) {
    std::sort(f.begin(), f.end());
    return f;
}

void check_sizes(const MeshPart& part) {
    const std::size_t n = part.mesh.points.size();
    if (part.global_ids.size() != n)
        throw InvalidMeshError("part: " + std::to_string(part.global_ids.size()) + " global ids for " +
                               std::to_string(n) + " points");
    if (!part.fixed.empty() && part.fixed.size() != n)
        throw InvalidMeshError("part: " + std::to_string(part.fixed.size()) + " fixed flags for " + std::to_string(n) +
                               " points");
    if (part.interface_parts.size() != part.interface_faces.size())
        throw InvalidMeshError("part: " + std::to_string(part.interface_parts.size()) + " neighbour parts for " +
                               std::to_string(part.interface_faces.size()) + " interface faces");
    for (const auto& f : part.interface_faces)
        for (VertexId v : f)
            if (v < 0 || static_cast<std::size_t>(v) >= n)
                throw InvalidMeshError("part: interface face with vertex " + std::to_string(v) + " out of range");
}

// The part as the schedule sees it: its real marked faces, then each
// interface face with its own frozen marker.
MeshData frozen_input(const MeshPart& part, FrozenInterface& frozen) {
    std::set<FaceKey> shared;
    for (const auto& f : part.interface_faces) shared.insert(sorted(f));
    MeshData d = part.mesh;
    d.faces.erase(std::remove_if(d.faces.begin(), d.faces.end(),
                                 [&](const MarkedFace& f) { return shared.count(sorted(f.v)) != 0; }),
                  d.faces.end());
    std::vector<int> real;
    for (const MarkedFace& f : d.faces) real.push_back(f.marker);
    frozen = frozen_interface_markers(real, static_cast<int>(part.interface_faces.size()));
    for (std::size_t k = 0; k < part.interface_faces.size(); ++k)
        d.faces.push_back(MarkedFace{part.interface_faces[k], frozen.first_marker - static_cast<int>(k)});
    return d;
}

// The improved mesh back into the part. Frozen vertices never move, so their
// exact coordinates find their old local index (a seeded renumbering may have
// reordered the handles).
void store_result(MeshPart& part, const TetMesh& mesh, const FrozenInterface& frozen) {
    std::map<std::array<double, 3>, std::size_t> frozen_index;
    for (std::size_t i = 0; i < part.mesh.points.size(); ++i) {
        const Vec3& p = part.mesh.points[i];
        frozen_index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, i);
    }
    const std::vector<FaceKey> faces = find_interface_faces(mesh, frozen);
    std::vector<VertexId> map;
    MeshData out = mesh.to_data(&map);
    out.faces.erase(std::remove_if(out.faces.begin(), out.faces.end(),
                                   [&](const MarkedFace& f) { return frozen.is_interface(f.marker); }),
                    out.faces.end());
    std::vector<std::int64_t> ids(out.points.size(), kNoGlobalId);
    std::vector<std::uint8_t> fixed(out.points.size(), 0);
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v) {
        if (!mesh.vertex_alive(v) || !mesh.vertex_data(v).fixed) continue;
        const Vec3& p = mesh.point(v);
        const auto it = frozen_index.find({p.x(), p.y(), p.z()});
        if (it == frozen_index.end()) throw std::logic_error("improve_part: a frozen vertex moved");
        ids[static_cast<std::size_t>(map[v])] = part.global_ids[it->second];
        fixed[static_cast<std::size_t>(map[v])] = part.fixed.empty() ? 0 : part.fixed[it->second];
    }
    for (std::size_t k = 0; k < faces.size(); ++k)
        for (int i = 0; i < 3; ++i) part.interface_faces[k][i] = map[faces[k][i]];
    const bool any_fixed = !part.fixed.empty();
    part.mesh = std::move(out);
    part.global_ids = std::move(ids);
    part.fixed = any_fixed ? std::move(fixed) : std::vector<std::uint8_t>{};
}

}  // namespace

ImproveResult improve_part(MeshPart& part, const ImproveOptions& options, const Logger& logger,
                           const ProgressCallback& progress) {
    validate_improve_options(options);
    if (options.boundary.mode == BoundaryMode::hausdorff)
        throw OptionError("boundary.mode: the hausdorff mode re-triangulates the surface across part interfaces; "
                          "parts support fixed, constrained and quadric");
    check_sizes(part);
    FrozenInterface frozen;
    const MeshData input = frozen_input(part, frozen);
    TetMesh mesh = TetMesh::from_data(input, nullptr, options.parallel.threads);
    for (const auto& f : part.interface_faces)
        for (VertexId v : f) mesh.set_fixed(v, true);
    for (std::size_t i = 0; i < part.fixed.size(); ++i)
        if (part.fixed[i]) mesh.set_fixed(static_cast<VertexId>(i), true);
    find_interface_faces(mesh, frozen);  // each one a boundary face, before any work
    ImproveResult r = improve_mesh_filtered(mesh, options, frozen_interface_filter(frozen), logger, progress);
    store_result(part, mesh, frozen);
    return r;
}

}  // namespace remesh

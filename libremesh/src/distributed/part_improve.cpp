// improve_part: the static schedule on one part of a distributed mesh, its
// interface faces frozen (distributed/frozen_interface.hpp).
#include <remesh/error.hpp>
#include <remesh/mesh_part.hpp>
#include <remesh/mesh_quality.hpp>

#include "distributed/frozen_interface.hpp"
#include "distributed/pinched_vertices.hpp"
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
// interface face with its own frozen marker. The part's tets, faces, labels
// and markers are moved out (the schedule's copy is the only one); its points
// stay, for the coordinates of the frozen vertices (store_result).
MeshData frozen_input(MeshPart& part, FrozenInterface& frozen) {
    std::set<FaceKey> shared;
    for (const auto& f : part.interface_faces) shared.insert(sorted(f));
    MeshData d;
    d.points = part.mesh.points;
    d.tets = std::move(part.mesh.tets);
    d.faces = std::move(part.mesh.faces);
    d.tet_labels = std::move(part.mesh.tet_labels);
    d.point_markers = std::move(part.mesh.point_markers);
    part.mesh.tets = {};
    part.mesh.faces = {};
    part.mesh.tet_labels = {};
    part.mesh.point_markers = {};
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

// The copies of a pinched vertex (pinched_vertices.hpp) are frozen, so they
// come back with their vertex's global id: one vertex again.
void merge_copies(MeshData& out, std::vector<std::int64_t>& ids, std::vector<std::uint8_t>& fixed,
                  std::vector<std::array<VertexId, 3>>& interface_faces) {
    std::map<std::int64_t, VertexId> first;
    std::vector<VertexId> renumber(out.points.size());
    VertexId next = 0;
    bool merged = false;
    for (std::size_t v = 0; v < out.points.size(); ++v) {
        if (ids[v] != kNoGlobalId) {
            const auto [it, added] = first.emplace(ids[v], next);
            if (!added) {
                renumber[v] = it->second;
                merged = true;
                continue;
            }
        }
        renumber[v] = next;
        out.points[static_cast<std::size_t>(next)] = out.points[v];
        if (!out.point_markers.empty()) out.point_markers[static_cast<std::size_t>(next)] = out.point_markers[v];
        ids[static_cast<std::size_t>(next)] = ids[v];
        fixed[static_cast<std::size_t>(next)] = fixed[v];
        ++next;
    }
    if (!merged) return;
    const auto n = static_cast<std::size_t>(next);
    out.points.resize(n);
    if (!out.point_markers.empty()) out.point_markers.resize(n);
    ids.resize(n);
    fixed.resize(n);
    for (TetVertices& t : out.tets)
        for (VertexId& v : t) v = renumber[static_cast<std::size_t>(v)];
    for (MarkedFace& f : out.faces)
        for (VertexId& v : f.v) v = renumber[static_cast<std::size_t>(v)];
    for (auto& f : interface_faces)
        for (VertexId& v : f) v = renumber[static_cast<std::size_t>(v)];
}

// The improved mesh back into the part. Frozen vertices never move, so their
// exact coordinates find their old local index (a seeded renumbering may have
// reordered the handles).
void store_result(MeshPart& part, const TetMesh& mesh, const FrozenInterface& frozen) {
    // Keyed by the frozen vertices' coordinates only: a map node per point
    // of the part (~90 bytes each) was the largest transient of a part
    // without interfaces.
    constexpr std::size_t kUnseen = static_cast<std::size_t>(-1);
    std::map<std::array<double, 3>, std::size_t> frozen_index;
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
        if (mesh.vertex_alive(v) && mesh.vertex_data(v).fixed) {
            const Vec3& p = mesh.point(v);
            frozen_index.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, kUnseen);
        }
    for (std::size_t i = 0; i < part.mesh.points.size(); ++i) {
        const Vec3& p = part.mesh.points[i];
        const auto it = frozen_index.find({p.x(), p.y(), p.z()});
        if (it != frozen_index.end() && it->second == kUnseen) it->second = i;  // the first point there, as before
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
        if (it == frozen_index.end() || it->second == kUnseen) throw std::logic_error("improve_part: a frozen vertex moved");
        ids[static_cast<std::size_t>(map[v])] = part.global_ids[it->second];
        fixed[static_cast<std::size_t>(map[v])] = part.fixed.empty() ? 0 : part.fixed[it->second];
    }
    for (std::size_t k = 0; k < faces.size(); ++k)
        for (int i = 0; i < 3; ++i) part.interface_faces[k][i] = map[faces[k][i]];
    merge_copies(out, ids, fixed, part.interface_faces);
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
    UnpinchedMesh input = unpinch(frozen_input(part, frozen));
    TetMesh mesh = TetMesh::from_data(input.mesh, nullptr, options.parallel.threads);
    // Only the TetMesh and the part's points (store_result) are needed from
    // here: the copy goes before the schedule's peak.
    input.mesh = MeshData{};
    // Interface vertices (every copy of a pinched vertex among them) and the
    // prescribed ones are fixed.
    std::vector<std::uint8_t> at_interface(static_cast<std::size_t>(mesh.vertex_capacity()), 0);
    for (const auto& f : find_interface_faces(mesh, frozen))  // each one a boundary face, before any work
        for (VertexId v : f) {
            mesh.set_fixed(v, true);
            at_interface[static_cast<std::size_t>(v)] = 1;
        }
    for (std::size_t i = 0; i < input.original.size(); ++i)
        if (!part.fixed.empty() && part.fixed[static_cast<std::size_t>(input.original[i])])
            mesh.set_fixed(static_cast<VertexId>(i), true);
    // An angle goal asks about the tets away from the interfaces: those at
    // an interface vertex (never moved, never removed, so its handle stays)
    // are the band the next round improves inside a part. Without this, the
    // goal-focused passes stall on them and hand over to the whole-part
    // schedule (a 5·10⁶-tet grid at N = 2: more CPU per rank than the single
    // process; docs/distributed.md).
    ImproveHooks hooks;
    hooks.accept = frozen_interface_filter(frozen);
    hooks.exempt_from_goal = [at_interface = std::move(at_interface)](const TetMesh& m, TetId t) {
        for (VertexId v : m.tet(t))
            if (static_cast<std::size_t>(v) < at_interface.size() && at_interface[static_cast<std::size_t>(v)]) return true;
        return false;
    };
    ImproveResult r = improve_mesh_filtered(mesh, options, hooks, logger, progress);
    store_result(part, mesh, frozen);
    return r;
}

TetMesh part_tet_mesh(const MeshPart& part, int threads) {
    return TetMesh::from_data(unpinch(part.mesh).mesh, nullptr, threads);
}

QualitySummary part_quality(const MeshPart& part, const QualityOptions& quality, int threads) {
    if (part.mesh.tets.empty()) return {};
    // Straight from the part's arrays: a TetMesh of it would cost more than
    // the part itself, at what was a rank's peak between improvements.
    return summarize_quality(part.mesh, quality, threads);
}

}  // namespace remesh

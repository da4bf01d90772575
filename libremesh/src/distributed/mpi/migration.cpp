// migrate (distributed.hpp): tets move to other ranks with their vertices
// and every datum the part holds. The receiving part numbers its vertices in
// ascending global id and its tets in (source rank, source order): the same
// parts for the same destinations, whatever the message timing.
#include "distributed/mpi/comm.hpp"
#include "distributed/mpi/face_links.hpp"
#include "distributed/mpi/migration.hpp"

#include <remesh/distributed.hpp>

#include <algorithm>
#include <array>
#include <map>

namespace remesh {

namespace {

struct TetRecord {
    std::array<std::int64_t, 4> v;  // global vertex ids
    std::array<std::int32_t, 4> marker;  // markers of the listed boundary faces
    std::int32_t label;
    std::uint8_t listed;  // bit f: face f is in the part's face list
};
struct VertexRecord {
    std::int64_t id;
    double x, y, z;
    std::int32_t marker;
    std::uint8_t fixed;
    std::uint8_t tag;  // migrate_tagged's
};

using FaceKey = std::array<VertexId, 3>;

FaceKey sorted(FaceKey f) {
    std::sort(f.begin(), f.end());
    return f;
}

// The listed faces by tet face: slot 4t+f -> index into mesh.faces.
std::vector<int> listed_faces(const MeshData& m) {
    std::map<FaceKey, int> by_key;
    for (std::size_t i = 0; i < m.faces.size(); ++i) by_key.emplace(sorted(m.faces[i].v), static_cast<int>(i));
    std::vector<int> slot(4 * m.tets.size(), -1);
    if (by_key.empty()) return slot;
    for (std::size_t t = 0; t < m.tets.size(); ++t)
        for (int f = 0; f < 4; ++f) {
            const TetVertices& tv = m.tets[t];
            const auto it = by_key.find(sorted({tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]}));
            if (it != by_key.end()) slot[4 * t + f] = it->second;
        }
    return slot;
}

void pack(const MeshPart& part, const std::vector<std::uint8_t>* tags, const std::vector<int>& destination, int size,
          std::vector<std::vector<TetRecord>>& tets, std::vector<std::vector<VertexRecord>>& vertices) {
    const MeshData& m = part.mesh;
    const std::vector<int> listed = listed_faces(m);
    tets.assign(static_cast<std::size_t>(size), {});
    vertices.assign(static_cast<std::size_t>(size), {});
    std::vector<int> sent_to(m.points.size(), -1);  // last destination a vertex went to
    // The records are reserved to size: grown by doubling, they were the
    // largest transient of a migration (about twice their size).
    std::vector<std::size_t> first(static_cast<std::size_t>(size) + 1, 0);  // counting sort by destination
    for (int d : destination) ++first[static_cast<std::size_t>(d) + 1];
    for (int d = 0; d < size; ++d) first[static_cast<std::size_t>(d) + 1] += first[static_cast<std::size_t>(d)];
    std::vector<std::size_t> order(m.tets.size()), next(first.begin(), first.end() - 1);
    for (std::size_t t = 0; t < m.tets.size(); ++t) order[next[static_cast<std::size_t>(destination[t])]++] = t;
    for (int d = 0; d < size; ++d) {
        const auto begin = order.begin() + static_cast<long>(first[static_cast<std::size_t>(d)]);
        const auto end = order.begin() + static_cast<long>(first[static_cast<std::size_t>(d) + 1]);
        tets[static_cast<std::size_t>(d)].reserve(static_cast<std::size_t>(end - begin));
        for (auto it = begin; it != end; ++it) {
            const std::size_t t = *it;
            TetRecord r{};
            r.label = m.tet_labels.empty() ? 0 : m.tet_labels[t];
            for (int i = 0; i < 4; ++i) {
                const auto v = static_cast<std::size_t>(m.tets[t][i]);
                r.v[i] = part.global_ids[v];
                if (sent_to[v] != d) {
                    sent_to[v] = d;
                    const Vec3& p = m.points[v];
                    vertices[static_cast<std::size_t>(d)].push_back(
                        VertexRecord{part.global_ids[v], p.x(), p.y(), p.z(),
                                     m.point_markers.empty() ? 0 : m.point_markers[v],
                                     static_cast<std::uint8_t>(part.fixed.empty() ? 0 : part.fixed[v]),
                                     static_cast<std::uint8_t>(tags ? (*tags)[v] : 0)});
                }
                const int face = listed[4 * t + static_cast<std::size_t>(i)];
                if (face >= 0) {
                    r.listed |= static_cast<std::uint8_t>(1u << i);
                    r.marker[i] = m.faces[static_cast<std::size_t>(face)].marker;
                }
            }
            tets[static_cast<std::size_t>(d)].push_back(r);
        }
    }
}

MeshPart unpack(const mpi::Received<TetRecord>& tets, const mpi::Received<VertexRecord>& vertices, bool labels,
                bool markers, bool fixed, std::vector<std::uint8_t>* tags) {
    std::vector<VertexRecord> all(vertices.m_data);
    std::sort(all.begin(), all.end(), [](const VertexRecord& a, const VertexRecord& b) { return a.id < b.id; });
    all.erase(std::unique(all.begin(), all.end(), [](const VertexRecord& a, const VertexRecord& b) { return a.id == b.id; }),
              all.end());
    MeshPart part;
    MeshData& m = part.mesh;
    m.points.reserve(all.size());
    part.global_ids.reserve(all.size());
    m.tets.reserve(tets.records());
    if (labels) m.tet_labels.reserve(tets.records());
    for (const VertexRecord& v : all) {
        m.points.emplace_back(v.x, v.y, v.z);
        part.global_ids.push_back(v.id);
        if (markers) m.point_markers.push_back(v.marker);
        if (fixed) part.fixed.push_back(v.fixed);
        if (tags) tags->push_back(v.tag);
    }
    auto local = [&](std::int64_t id) {
        return static_cast<VertexId>(std::lower_bound(part.global_ids.begin(), part.global_ids.end(), id) -
                                     part.global_ids.begin());
    };
    for (const auto& from : tets)
        for (const TetRecord& r : from) {
            const TetVertices t{local(r.v[0]), local(r.v[1]), local(r.v[2]), local(r.v[3])};
            m.tets.push_back(t);
            if (labels) m.tet_labels.push_back(r.label);
            for (int f = 0; f < 4; ++f)
                if (r.listed & (1u << f))
                    m.faces.push_back(MarkedFace{{t[kFaceVertex[f][0]], t[kFaceVertex[f][1]], t[kFaceVertex[f][2]]}, r.marker[f]});
        }
    return part;
}

}  // namespace

namespace mpi {

double migrate_tagged(const Comm& c, MeshPart& part, const std::vector<int>& destination,
                      std::vector<std::uint8_t>* tags) {
    mpi::agree_on_errors(c, [&] {
        if (destination.size() != part.mesh.tets.size())
            throw InvalidMeshError("migrate: " + std::to_string(destination.size()) + " destinations for " +
                                   std::to_string(part.mesh.tets.size()) + " tets");
        for (int d : destination)
            if (d < 0 || d >= c.size) throw InvalidMeshError("migrate: destination rank " + std::to_string(d));
        if (part.global_ids.size() != part.mesh.points.size())
            throw InvalidMeshError("migrate: a global id per point is needed");
        for (std::int64_t id : part.global_ids)
            if (id < 0) throw InvalidMeshError("migrate: a point has no global id");
    });
    // The optional arrays travel if any rank has them (others send zeros).
    const bool labels = mpi::max(c, static_cast<long long>(!part.mesh.tet_labels.empty())) != 0;
    const bool markers = mpi::max(c, static_cast<long long>(!part.mesh.point_markers.empty())) != 0;
    const bool fixed = mpi::max(c, static_cast<long long>(!part.fixed.empty())) != 0;
    std::vector<std::vector<TetRecord>> tets;
    std::vector<std::vector<VertexRecord>> vertices;
    pack(part, tags, destination, c.size, tets, vertices);
    if (tags) tags->clear();
    part = MeshPart{};  // the old part's memory goes before the new one arrives
    double bytes = 0;
    {
        // The received records go before the new part is linked (with the
        // caller's old links, the rank's peak: armadillo_large, N = 4).
        const auto got_tets = mpi::exchange(c, std::move(tets), &bytes);
        const auto got_vertices = mpi::exchange(c, std::move(vertices), &bytes);
        part = unpack(got_tets, got_vertices, labels, markers, fixed, tags);
    }
    std::string problem;
    const mpi::FaceLinks links = mpi::link_faces(c, part, {}, &bytes, &problem);
    mpi::agree_on_problem(c, problem);
    mpi::store_interfaces(c, part, links);
    return bytes;
}

}  // namespace mpi

double migrate(MPI_Comm comm, MeshPart& part, const std::vector<int>& destination) {
    return mpi::migrate_tagged(mpi::Comm(comm), part, destination, nullptr);
}

void find_interfaces(MPI_Comm comm, MeshPart& part) {
    const mpi::Comm c(comm);
    mpi::agree_on_errors(c, [&] {
        if (part.global_ids.size() != part.mesh.points.size())
            throw InvalidMeshError("find_interfaces: a global id per point is needed");
    });
    std::string problem;
    const mpi::FaceLinks links = mpi::link_faces(c, part, {}, nullptr, &problem);
    mpi::agree_on_problem(c, problem);
    mpi::store_interfaces(c, part, links);
}

}  // namespace remesh

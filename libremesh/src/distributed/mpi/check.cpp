// check_distributed (distributed.hpp): the global mesh's conformity and
// validity without gathering it.
#include "distributed/mpi/comm.hpp"
#include "distributed/mpi/face_links.hpp"

#include <remesh/distributed.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <array>
#include <set>

namespace remesh {

namespace {

struct SharedVertex {  // an interface vertex, sent to its id's home rank
    std::int64_t id;
    double x, y, z;
};

// Each part on its own: a valid mesh, its volume and boundary.
void check_part(const MeshPart& part, DistributedCheck& local, std::vector<std::string>& problems) {
    if (part.mesh.tets.empty()) return;
    try {
        const TetMesh mesh = part_tet_mesh(part);
        const CheckReport r = check_mesh(mesh);
        problems.insert(problems.end(), r.problems.begin(), r.problems.end());
        for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
            if (!mesh.tet_alive(t)) continue;
            local.volume += mesh.volume(t);
            if (mesh.volume(t) <= 0) problems.push_back("tet " + std::to_string(t) + " is not positive");
        }
    } catch (const std::exception& e) {
        problems.push_back(e.what());
    }
}

// The faces linked to other ranks must be exactly the part's interface list.
void check_links(const mpi::Comm& c, const MeshPart& part, const mpi::FaceLinks& links, DistributedCheck& local,
                 std::vector<std::string>& problems) {
    std::set<std::array<VertexId, 3>> listed;
    for (auto f : part.interface_faces) {
        std::sort(f.begin(), f.end());
        listed.insert(f);
    }
    long linked = 0;
    for (std::size_t s = 0; s < links.neighbor.size(); ++s) {
        if (links.neighbor[s] < 0) {
            ++local.boundary_faces;
            continue;
        }
        if (links.neighbor_rank[s] == c.rank) continue;
        ++linked;
        const TetVertices& tv = part.mesh.tets[s / 4];
        const int f = static_cast<int>(s % 4);
        std::array<VertexId, 3> k{tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]};
        std::sort(k.begin(), k.end());
        if (!listed.count(k)) problems.push_back("a face shared with rank " + std::to_string(links.neighbor_rank[s]) +
                                                 " is not in the interface list");
    }
    if (linked != static_cast<long>(part.interface_faces.size()))
        problems.push_back(std::to_string(part.interface_faces.size()) + " interface faces listed, " +
                           std::to_string(linked) + " shared");
    local.interface_faces += linked;
}

// Shared vertices: one position everywhere; counted once (at their home).
long check_shared_vertices(const mpi::Comm& c, const MeshPart& part, std::vector<std::string>& problems) {
    std::vector<std::uint8_t> shared(part.mesh.points.size(), 0);
    for (const auto& f : part.interface_faces)
        for (VertexId v : f) shared[static_cast<std::size_t>(v)] = 1;
    std::vector<std::vector<SharedVertex>> send(static_cast<std::size_t>(c.size));
    long own = 0;
    for (std::size_t v = 0; v < shared.size(); ++v) {
        const Vec3& p = part.mesh.points[v];
        if (!shared[v]) {
            ++own;
            continue;
        }
        const auto id = static_cast<std::uint64_t>(part.global_ids[v]);
        send[static_cast<std::size_t>(mpi::home_rank(id, 0, 0, c.size))].push_back({part.global_ids[v], p.x(), p.y(), p.z()});
    }
    std::vector<SharedVertex> all;
    for (const auto& from : mpi::exchange(c, std::move(send), nullptr)) all.insert(all.end(), from.begin(), from.end());
    std::sort(all.begin(), all.end(), [](const SharedVertex& a, const SharedVertex& b) { return a.id < b.id; });
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (i > 0 && all[i].id == all[i - 1].id) {
            if (all[i].x != all[i - 1].x || all[i].y != all[i - 1].y || all[i].z != all[i - 1].z)
                problems.push_back("shared vertex " + std::to_string(all[i].id) + " has two positions");
            continue;
        }
        ++own;
    }
    return own;
}

std::vector<std::string> all_problems(const mpi::Comm& c, const std::vector<std::string>& mine) {
    std::string text;
    for (const std::string& p : mine) text += "rank " + std::to_string(c.rank) + ": " + p + "\n";
    const int length = static_cast<int>(text.size());
    std::vector<int> lengths(static_cast<std::size_t>(c.size)), offsets(static_cast<std::size_t>(c.size));
    MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, c.comm);
    int total = 0;
    for (int r = 0; r < c.size; ++r) {
        offsets[static_cast<std::size_t>(r)] = total;
        total += lengths[static_cast<std::size_t>(r)];
    }
    std::string joined(static_cast<std::size_t>(total), ' ');
    MPI_Allgatherv(text.data(), length, MPI_CHAR, joined.data(), lengths.data(), offsets.data(), MPI_CHAR, c.comm);
    std::vector<std::string> out;
    for (std::size_t a = 0, b; a < joined.size(); a = b + 1) {
        b = joined.find('\n', a);
        out.push_back(joined.substr(a, b - a));
    }
    return out;
}

}  // namespace

DistributedCheck check_distributed(MPI_Comm comm, const MeshPart& part) {
    const mpi::Comm c(comm);
    DistributedCheck local;
    std::vector<std::string> problems;
    mpi::agree_on_errors(c, [&] {
        if (part.global_ids.size() != part.mesh.points.size())
            throw InvalidMeshError("check_distributed: a global id per point is needed");
    });
    check_part(part, local, problems);
    std::string link_problem;
    const mpi::FaceLinks links = mpi::link_faces(c, part, {}, nullptr, &link_problem);
    if (!link_problem.empty()) problems.push_back(link_problem);
    check_links(c, part, links, local, problems);
    const long vertices = check_shared_vertices(c, part, problems);
    DistributedCheck out;
    out.tets = mpi::sum(c, static_cast<long long>(part.mesh.tets.size()));
    out.vertices = mpi::sum(c, static_cast<long long>(vertices));
    out.boundary_faces = mpi::sum(c, static_cast<long long>(local.boundary_faces));
    out.interface_faces = mpi::sum(c, static_cast<long long>(local.interface_faces)) / 2;
    out.volume = mpi::sum(c, local.volume);
    out.problems = all_problems(c, problems);
    return out;
}

}  // namespace remesh

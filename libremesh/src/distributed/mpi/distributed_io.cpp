// read_distributed, write_distributed, gather_mesh (distributed.hpp).
#include "distributed/mpi/comm.hpp"

#include <remesh/distributed.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>
#include <tuple>

namespace remesh {

namespace {

bool is_pvtu(const std::string& path) {
    return path.size() > 5 && path.compare(path.size() - 5, 5, ".pvtu") == 0;
}

std::string directory_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// The Source of every <Piece> of a .pvtu, relative to its directory.
std::vector<std::string> pvtu_pieces(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw IoError(path, 0, "cannot open file");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    if (s.find("PUnstructuredGrid") == std::string::npos) throw IoError(path, 0, "not a VTK XML PUnstructuredGrid file");
    std::vector<std::string> pieces;
    const std::regex piece("<Piece[^>]*Source=\"([^\"]*)\"");
    for (auto it = std::sregex_iterator(s.begin(), s.end(), piece); it != std::sregex_iterator(); ++it)
        pieces.push_back(directory_of(path) + (*it)[1].str());
    if (pieces.empty()) throw IoError(path, 0, "no <Piece Source=...> in the file");
    return pieces;
}

// This rank's pieces (i mod N), one after the other.
MeshData read_own_pieces(const std::vector<std::string>& pieces, int rank, int size) {
    MeshData all;
    for (std::size_t i = static_cast<std::size_t>(rank); i < pieces.size(); i += static_cast<std::size_t>(size)) {
        const MeshData d = read_mesh(pieces[i]);
        const auto base = static_cast<VertexId>(all.points.size());
        all.points.insert(all.points.end(), d.points.begin(), d.points.end());
        std::vector<int> markers = d.point_markers;
        markers.resize(d.points.size(), 0);
        all.point_markers.resize(all.points.size() - d.points.size(), 0);
        all.point_markers.insert(all.point_markers.end(), markers.begin(), markers.end());
        for (TetVertices t : d.tets) {
            for (VertexId& v : t) v += base;
            all.tets.push_back(t);
        }
        std::vector<int> labels = d.tet_labels;
        labels.resize(d.tets.size(), 0);
        all.tet_labels.resize(all.tets.size() - d.tets.size(), 0);
        all.tet_labels.insert(all.tet_labels.end(), labels.begin(), labels.end());
        for (MarkedFace f : d.faces) {
            for (VertexId& v : f.v) v += base;
            all.faces.push_back(f);
        }
    }
    return all;
}

struct PointOffer {  // a point sent to its coordinates' home rank for an id
    std::array<std::uint64_t, 3> bits;
    std::int32_t index;
};
struct PointId {
    std::int32_t index;
    std::int64_t id;
};

std::uint64_t bits_of(double x) {
    if (x == 0) x = 0;  // -0 and +0 are one coordinate
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

// Global ids from coordinates: equal points of different pieces are one
// vertex. Each home rank numbers its distinct points in ascending bits.
std::vector<std::int64_t> ids_by_position(const mpi::Comm& c, const MeshData& d) {
    std::vector<std::vector<PointOffer>> offers(static_cast<std::size_t>(c.size));
    for (std::size_t i = 0; i < d.points.size(); ++i) {
        const PointOffer o{{bits_of(d.points[i].x()), bits_of(d.points[i].y()), bits_of(d.points[i].z())},
                           static_cast<std::int32_t>(i)};
        offers[static_cast<std::size_t>(mpi::home_rank(o.bits[0], o.bits[1], o.bits[2], c.size))].push_back(o);
    }
    const auto got = mpi::exchange(c, std::move(offers), nullptr);
    std::vector<std::tuple<std::array<std::uint64_t, 3>, int, std::int32_t>> all;
    for (int r = 0; r < c.size; ++r)
        for (const PointOffer& o : got[static_cast<std::size_t>(r)]) all.emplace_back(o.bits, r, o.index);
    std::sort(all.begin(), all.end());
    long long distinct = 0;
    for (std::size_t i = 0; i < all.size(); ++i) distinct += i == 0 || std::get<0>(all[i]) != std::get<0>(all[i - 1]);
    long long next = mpi::exclusive_sum(c, distinct) - 1;
    std::vector<std::vector<PointId>> answers(static_cast<std::size_t>(c.size));
    for (std::size_t i = 0; i < all.size(); ++i) {
        if (i == 0 || std::get<0>(all[i]) != std::get<0>(all[i - 1])) ++next;
        answers[static_cast<std::size_t>(std::get<1>(all[i]))].push_back({std::get<2>(all[i]), next});
    }
    std::vector<std::int64_t> ids(d.points.size(), kNoGlobalId);
    for (const auto& from : mpi::exchange(c, std::move(answers), nullptr))
        for (const PointId& p : from) ids[static_cast<std::size_t>(p.index)] = p.id;
    return ids;
}

// One local vertex per global id (pieces on one rank share points too).
MeshPart merge_by_id(MeshData d, const std::vector<std::int64_t>& ids) {
    MeshPart part;
    std::vector<std::int64_t> unique = ids;
    std::sort(unique.begin(), unique.end());
    unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
    auto local = [&](std::int64_t id) {
        return static_cast<VertexId>(std::lower_bound(unique.begin(), unique.end(), id) - unique.begin());
    };
    part.mesh.points.resize(unique.size());
    part.mesh.point_markers.resize(unique.size(), 0);
    for (std::size_t i = 0; i < ids.size(); ++i) {
        part.mesh.points[static_cast<std::size_t>(local(ids[i]))] = d.points[i];
        part.mesh.point_markers[static_cast<std::size_t>(local(ids[i]))] = d.point_markers[i];
    }
    for (TetVertices& t : d.tets)
        for (VertexId& v : t) v = local(ids[static_cast<std::size_t>(v)]);
    for (MarkedFace& f : d.faces)
        for (VertexId& v : f.v) v = local(ids[static_cast<std::size_t>(v)]);
    part.mesh.tets = std::move(d.tets);
    part.mesh.tet_labels = std::move(d.tet_labels);
    part.mesh.faces = std::move(d.faces);
    part.global_ids = std::move(unique);
    return part;
}

MeshPart read_pieces(const mpi::Comm& c, const std::string& path) {
    MeshData mine;
    mpi::agree_on_errors(c, [&] { mine = read_own_pieces(pvtu_pieces(path), c.rank, c.size); });
    const std::vector<std::int64_t> ids = ids_by_position(c, mine);
    MeshPart part = merge_by_id(std::move(mine), ids);
    find_interfaces(c.comm, part);
    return part;
}

// Rank 0 reads; contiguous blocks of tets go to the ranks (the first
// partition then balances them properly).
MeshPart read_and_scatter(const mpi::Comm& c, const std::string& path) {
    MeshPart part;
    mpi::agree_on_errors(c, [&] {
        if (c.rank != 0) return;
        part.mesh = read_mesh(path);
        part.global_ids.resize(part.mesh.points.size());
        std::iota(part.global_ids.begin(), part.global_ids.end(), std::int64_t{0});
    });
    const std::size_t n = part.mesh.tets.size();
    std::vector<int> block(n);
    for (std::size_t t = 0; t < n; ++t)
        block[t] = static_cast<int>(static_cast<unsigned long long>(t) * static_cast<unsigned long long>(c.size) / n);
    migrate(c.comm, part, block);
    return part;
}

std::string stem_of(const std::string& path) {
    const std::string dir = directory_of(path);
    return path.substr(dir.size(), path.size() - dir.size() - 5);
}

void write_pieces(const mpi::Comm& c, const std::string& path, const MeshPart& part) {
    const std::string piece = stem_of(path) + "_" + std::to_string(c.rank) + ".vtu";
    mpi::agree_on_errors(c, [&] {
        // The same arrays in every piece (the .pvtu declares them once).
        MeshData d = part.mesh;
        d.tet_labels.resize(d.tets.size(), 0);
        d.point_markers.resize(d.points.size(), 0);
        std::vector<double> ids(part.global_ids.begin(), part.global_ids.end()), fixed(d.points.size(), 0.0);
        for (std::size_t i = 0; i < part.fixed.size(); ++i) fixed[i] = part.fixed[i];
        write_vtu(directory_of(path) + piece, d,
                  {NamedArray{"rank", 1, std::vector<double>(d.tets.size(), static_cast<double>(c.rank))}},
                  {NamedArray{"global_id", 1, ids}, NamedArray{"fixed", 1, fixed}});
    });
    const bool markers = mpi::min(c, part.mesh.faces.empty() ? 0.0 : 1.0) > 0;  // every piece has the array
    mpi::agree_on_errors(c, [&] {
        if (c.rank != 0) return;
        std::ostringstream x;
        x << "<?xml version=\"1.0\"?>\n"
          << "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
          << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
          << "    <PPointData>\n"
          << "      <PDataArray type=\"Int32\" Name=\"point_marker\"/>\n"
          << "      <PDataArray type=\"Float64\" Name=\"global_id\"/>\n"
          << "      <PDataArray type=\"Float64\" Name=\"fixed\"/>\n"
          << "    </PPointData>\n"
          << "    <PCellData>\n"
          << "      <PDataArray type=\"Int32\" Name=\"label\"/>\n"
          << (markers ? "      <PDataArray type=\"Int32\" Name=\"marker\"/>\n" : "")
          << "      <PDataArray type=\"Float64\" Name=\"rank\"/>\n"
          << "    </PCellData>\n"
          << "    <PPoints>\n      <PDataArray type=\"Float64\" NumberOfComponents=\"3\"/>\n    </PPoints>\n";
        for (int r = 0; r < c.size; ++r) x << "    <Piece Source=\"" << stem_of(path) << "_" << r << ".vtu\"/>\n";
        x << "  </PUnstructuredGrid>\n</VTKFile>\n";
        const std::string tmp = path + ".tmp";
        {
            std::ofstream out(tmp);
            out << x.str();
            if (!out) throw IoError(path, 0, "cannot write file");
        }
        if (std::rename(tmp.c_str(), path.c_str()) != 0) throw IoError(path, 0, "cannot write file");
    });
}

}  // namespace

MeshPart read_distributed(MPI_Comm comm, const std::string& path) {
    const mpi::Comm c(comm);
    return is_pvtu(path) ? read_pieces(c, path) : read_and_scatter(c, path);
}

void write_distributed(MPI_Comm comm, const std::string& path, const MeshPart& part) {
    const mpi::Comm c(comm);
    if (is_pvtu(path)) return write_pieces(c, path, part);
    mpi::agree_on_errors(c, [&] { mesh_format(path); });  // a bad extension before the gathering
    const MeshData whole = gather_mesh(comm, part, 0);
    mpi::agree_on_errors(c, [&] {
        if (c.rank == 0) write_mesh(path, whole);
    });
}

MeshData gather_mesh(MPI_Comm comm, const MeshPart& part, int root) {
    MeshPart copy = part;
    migrate(comm, copy, std::vector<int>(copy.mesh.tets.size(), root));
    return std::move(copy.mesh);
}

}  // namespace remesh

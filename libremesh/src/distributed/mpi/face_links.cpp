// Linking the faces of the distributed mesh across ranks (face_links.hpp).
#include "distributed/mpi/face_links.hpp"

#include <remesh/types.hpp>

#include <algorithm>
#include <array>
#include <tuple>

namespace remesh::mpi {

namespace {

using Key = std::array<std::int64_t, 3>;

Key face_key(const MeshPart& part, std::size_t t, int f) {
    const TetVertices& tv = part.mesh.tets[t];
    Key k{};
    for (int i = 0; i < 3; ++i) k[i] = part.global_ids[static_cast<std::size_t>(tv[kFaceVertex[f][i]])];
    std::sort(k.begin(), k.end());
    return k;
}

struct Offer {  // a face no local tet shares, sent to its key's home rank
    Key key;
    std::int64_t tet;
    std::int32_t slot;
    std::uint8_t flag;
};
struct Answer {  // the home rank's reply: who is across the face
    std::int32_t slot;
    std::int32_t rank;
    std::int64_t tet;
    std::uint8_t flag;
};

std::string key_text(const Key& k) {
    return std::to_string(k[0]) + " " + std::to_string(k[1]) + " " + std::to_string(k[2]);
}

}  // namespace

FaceLinks link_faces(const Comm& c, const MeshPart& part, const std::vector<std::uint8_t>& flags, double* bytes,
                     std::string* problem) {
    const std::size_t n = part.mesh.tets.size();
    FaceLinks links;
    links.tet_offset = exclusive_sum(c, static_cast<long long>(n));
    links.neighbor.assign(4 * n, -1);
    links.neighbor_rank.assign(4 * n, -1);
    links.neighbor_flag.assign(4 * n, 0);
    auto flag_of = [&](std::size_t t) { return flags.empty() ? std::uint8_t{0} : flags[t]; };
    // Matched by local vertex ids (a rank's global ids are one-to-one with
    // them): half the bytes of global keys, the largest transient of a
    // migration. Only the unmatched faces need their global key.
    std::vector<std::pair<std::array<VertexId, 3>, std::int32_t>> faces;
    faces.reserve(4 * n);
    for (std::size_t t = 0; t < n; ++t)
        for (int f = 0; f < 4; ++f) {
            const TetVertices& tv = part.mesh.tets[t];
            std::array<VertexId, 3> k{tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]};
            std::sort(k.begin(), k.end());
            faces.emplace_back(k, static_cast<std::int32_t>(4 * t + f));
        }
    std::sort(faces.begin(), faces.end());
    std::vector<std::vector<Offer>> offers(static_cast<std::size_t>(c.size));
    for (std::size_t i = 0; i < faces.size();) {
        std::size_t j = i;
        while (j < faces.size() && faces[j].first == faces[i].first) ++j;
        const std::int32_t s0 = faces[i].second;
        const Key k = face_key(part, static_cast<std::size_t>(s0 / 4), s0 % 4);
        if (j - i == 2) {
            const std::int32_t a = faces[i].second, b = faces[i + 1].second;
            links.neighbor[a] = links.tet_offset + b / 4;
            links.neighbor[b] = links.tet_offset + a / 4;
            links.neighbor_rank[a] = links.neighbor_rank[b] = c.rank;
            links.neighbor_flag[a] = flag_of(static_cast<std::size_t>(b / 4));
            links.neighbor_flag[b] = flag_of(static_cast<std::size_t>(a / 4));
        } else if (j - i == 1) {
            const std::int32_t s = faces[i].second;
            offers[static_cast<std::size_t>(home_rank(k[0], k[1], k[2], c.size))].push_back(
                Offer{k, links.tet_offset + s / 4, s, flag_of(static_cast<std::size_t>(s / 4))});
        } else if (problem && problem->empty()) {
            *problem = "face of global vertices " + key_text(k) + " is in " + std::to_string(j - i) + " tets";
        }
        i = j;
    }
    const auto got = exchange(c, std::move(offers), bytes);
    std::vector<std::tuple<Key, int, Offer>> all;
    for (int r = 0; r < c.size; ++r)
        for (const Offer& o : got[static_cast<std::size_t>(r)]) all.emplace_back(o.key, r, o);
    std::sort(all.begin(), all.end(), [](const auto& x, const auto& y) {
        return std::tie(std::get<0>(x), std::get<1>(x), std::get<2>(x).slot) <
               std::tie(std::get<0>(y), std::get<1>(y), std::get<2>(y).slot);
    });
    std::vector<std::vector<Answer>> answers(static_cast<std::size_t>(c.size));
    for (std::size_t i = 0; i < all.size();) {
        std::size_t j = i;
        while (j < all.size() && std::get<0>(all[j]) == std::get<0>(all[i])) ++j;
        if (j - i == 2) {
            for (int side = 0; side < 2; ++side) {
                const auto& me = all[i + static_cast<std::size_t>(side)];
                const auto& other = all[i + static_cast<std::size_t>(1 - side)];
                answers[static_cast<std::size_t>(std::get<1>(me))].push_back(
                    Answer{std::get<2>(me).slot, std::get<1>(other), std::get<2>(other).tet, std::get<2>(other).flag});
            }
        } else if (j - i > 2 && problem && problem->empty()) {
            *problem = "face of global vertices " + key_text(std::get<0>(all[i])) + " is in " + std::to_string(j - i) +
                       " tets of different parts";
        }
        i = j;
    }
    for (const auto& from : exchange(c, std::move(answers), bytes))
        for (const Answer& a : from) {
            links.neighbor[a.slot] = a.tet;
            links.neighbor_rank[a.slot] = a.rank;
            links.neighbor_flag[a.slot] = a.flag;
        }
    return links;
}

void store_interfaces(const Comm& c, MeshPart& part, const FaceLinks& links) {
    part.interface_faces.clear();
    part.interface_parts.clear();
    for (std::size_t s = 0; s < links.neighbor.size(); ++s) {
        if (links.neighbor_rank[s] < 0 || links.neighbor_rank[s] == c.rank) continue;
        const TetVertices& tv = part.mesh.tets[s / 4];
        const int f = static_cast<int>(s % 4);
        part.interface_faces.push_back({tv[kFaceVertex[f][0]], tv[kFaceVertex[f][1]], tv[kFaceVertex[f][2]]});
        part.interface_parts.push_back(links.neighbor_rank[s]);
    }
}

}  // namespace remesh::mpi

// Seeded renumbering of a mesh, for ImproveOptions::seed.
#include "schedule/seeded_renumbering.hpp"

#include <numeric>
#include <utility>
#include <vector>

namespace remesh {

namespace {

struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    // Uniform in [0, n) up to a bias below n / 2^64 (negligible for meshes).
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(next() % n); }
};

// perm[i] = the new index of element i.
std::vector<int> random_permutation(std::size_t n, SplitMix64& rng) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
    std::vector<int> perm(n);
    for (std::size_t i = 0; i < n; ++i) perm[order[i]] = static_cast<int>(i);
    return perm;
}

// One of the 12 even permutations of (a, b, c, d): they keep the orientation.
TetVertices even_permutation(const TetVertices& t, std::size_t k) {
    static constexpr int kEven[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2},
                                         {1, 2, 0, 3}, {1, 3, 2, 0}, {2, 0, 1, 3}, {2, 1, 3, 0},
                                         {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
    return {t[kEven[k][0]], t[kEven[k][1]], t[kEven[k][2]], t[kEven[k][3]]};
}

}  // namespace

TetMesh seeded_renumbering(const TetMesh& mesh, std::uint64_t seed, int threads) {
    std::vector<VertexId> compact;  // handle -> index in `data`
    const MeshData data = mesh.to_data(&compact);
    SplitMix64 rng{seed};
    const std::vector<int> vperm = random_permutation(data.points.size(), rng);
    const std::vector<int> tperm = random_permutation(data.tets.size(), rng);

    MeshData out;
    out.points.resize(data.points.size());
    for (std::size_t i = 0; i < data.points.size(); ++i) out.points[vperm[i]] = data.points[i];
    if (!data.point_markers.empty()) {
        out.point_markers.resize(data.point_markers.size());
        for (std::size_t i = 0; i < data.point_markers.size(); ++i) out.point_markers[vperm[i]] = data.point_markers[i];
    }
    out.tets.resize(data.tets.size());
    for (std::size_t t = 0; t < data.tets.size(); ++t) {
        TetVertices v = data.tets[t];
        for (VertexId& x : v) x = vperm[x];
        out.tets[tperm[t]] = even_permutation(v, rng.below(12));
    }
    if (!data.tet_labels.empty()) {
        out.tet_labels.resize(data.tet_labels.size());
        for (std::size_t t = 0; t < data.tet_labels.size(); ++t) out.tet_labels[tperm[t]] = data.tet_labels[t];
    }
    out.faces = data.faces;
    for (MarkedFace& f : out.faces)
        for (VertexId& x : f.v) x = vperm[x];

    TetMesh result = TetMesh::from_data(out, nullptr, threads);
    for (VertexId h = 0; h < mesh.vertex_capacity(); ++h)
        if (mesh.vertex_alive(h)) result.set_vertex_data(vperm[compact[h]], mesh.vertex_data(h));
    return result;
}

}  // namespace remesh

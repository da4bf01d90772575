// Composition of transfer maps (dynamic.hpp): a step taken in sub-steps
// returns one map from the step's old numbering to its new one, the product
// of the sub-steps' maps. Rows of a product of row-stochastic matrices sum to
// 1 and volume-weighted averages compose into volume-weighted averages, so the
// product keeps what each factor guarantees (partition of unity, conservation
// where the domain is kept, linear fields reproduced where no vertex left it).
#include "dynamic/transfer_maps.hpp"

#include <algorithm>
#include <stdexcept>

namespace remesh {

namespace {

/// C = B·A for CSR matrices (B: rows of `second` over the middle numbering,
/// A: rows of the middle numbering over the first's old one). Sources of each
/// row ascending, so the result does not depend on insertion order.
void multiply(const std::vector<std::int32_t>& b_off, const std::vector<std::int32_t>& b_src,
              const std::vector<double>& b_w, const std::vector<std::int32_t>& a_off,
              const std::vector<std::int32_t>& a_src, const std::vector<double>& a_w, int columns,
              std::vector<std::int32_t>& c_off, std::vector<std::int32_t>& c_src, std::vector<double>& c_w) {
    c_off.assign(1, 0);
    c_src.clear();
    c_w.clear();
    std::vector<double> acc(static_cast<size_t>(columns), 0.0);
    std::vector<std::uint8_t> seen(static_cast<size_t>(columns), 0);
    std::vector<std::int32_t> touched;
    const size_t rows = b_off.empty() ? 0 : b_off.size() - 1;
    for (size_t r = 0; r < rows; ++r) {
        touched.clear();
        for (std::int32_t e = b_off[r]; e < b_off[r + 1]; ++e) {
            const std::int32_t mid = b_src[e];
            for (std::int32_t f = a_off[mid]; f < a_off[mid + 1]; ++f) {
                const std::int32_t o = a_src[f];
                if (!seen[o]) seen[o] = 1, touched.push_back(o);
                acc[o] += b_w[e] * a_w[f];
            }
        }
        std::sort(touched.begin(), touched.end());
        for (std::int32_t o : touched) {
            c_src.push_back(o);
            c_w.push_back(acc[o]);
            acc[o] = 0.0;
            seen[o] = 0;
        }
        c_off.push_back(static_cast<std::int32_t>(c_src.size()));
    }
}

/// The source of a row with the largest weight (the first on ties).
std::int32_t heaviest_source(const std::vector<std::int32_t>& off, const std::vector<std::int32_t>& src,
                             const std::vector<double>& w, std::int32_t row) {
    std::int32_t best = -1;
    double best_w = -1.0;
    for (std::int32_t e = off[row]; e < off[row + 1]; ++e)
        if (w[e] > best_w) best_w = w[e], best = src[e];
    return best;
}

}  // namespace

TransferMaps compose_transfer_maps(const TransferMaps& first, const TransferMaps& second) {
    if (first.identity) return second.identity ? first : second;
    if (second.identity) return first;
    const int middle_tets = static_cast<int>(first.tet_offsets.size()) - 1;
    const int middle_vertices = static_cast<int>(first.vertex_offsets.size()) - 1;
    if (second.old_tets != middle_tets || second.old_vertices != middle_vertices)
        throw std::logic_error("compose_transfer_maps: the second map does not start where the first ends");
    TransferMaps c;
    c.old_tets = first.old_tets;
    c.old_vertices = first.old_vertices;
    c.identity = false;
    multiply(second.tet_offsets, second.tet_sources, second.tet_weights, first.tet_offsets, first.tet_sources,
             first.tet_weights, first.old_tets, c.tet_offsets, c.tet_sources, c.tet_weights);
    multiply(second.vertex_offsets, second.vertex_sources, second.vertex_weights, first.vertex_offsets,
             first.vertex_sources, first.vertex_weights, first.old_vertices, c.vertex_offsets, c.vertex_sources,
             c.vertex_weights);
    // A vertex that maps 1:1 through the second map keeps the first map's
    // containing tet; one placed in a middle tet takes that tet's heaviest
    // old source (the old tet it overlaps most).
    const size_t n = second.vertex_old_tet.size();
    c.vertex_old_tet.assign(n, -1);
    for (size_t v = 0; v < n; ++v) {
        const std::int32_t mid_tet = second.vertex_old_tet[v];
        if (mid_tet >= 0) {
            c.vertex_old_tet[v] = heaviest_source(first.tet_offsets, first.tet_sources, first.tet_weights, mid_tet);
        } else {
            const std::int32_t b = second.vertex_offsets[v];
            if (second.vertex_offsets[v + 1] - b == 1) c.vertex_old_tet[v] = first.vertex_old_tet[second.vertex_sources[b]];
        }
    }
    return c;
}

}  // namespace remesh

#include "dynamic/transfer_maps.hpp"

#include "geometry/tet_intersection.hpp"
#include "geometry/tet_locator.hpp"


#include <Eigen/Eigenvalues>

#include <algorithm>
#include <unordered_map>
#include <cmath>

namespace remesh {

Numbering Numbering::of(const TetMesh& mesh) {
    Numbering n;
    n.tet_index.assign(mesh.tet_capacity(), -1);
    n.vertex_index.assign(mesh.vertex_capacity(), -1);
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t)) n.tet_index[t] = n.tets++;
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
        if (mesh.vertex_alive(v)) n.vertex_index[v] = n.vertices++;
    return n;
}

TransferMaps identity_transfer(int tets, int vertices) {
    TransferMaps m;
    m.old_tets = tets;
    m.old_vertices = vertices;
    m.identity = true;
    m.tet_offsets.resize(tets + 1);
    m.tet_sources.resize(tets);
    m.tet_weights.assign(tets, 1.0);
    for (int j = 0; j <= tets; ++j) m.tet_offsets[j] = j;
    for (int j = 0; j < tets; ++j) m.tet_sources[j] = j;
    m.vertex_offsets.resize(vertices + 1);
    m.vertex_sources.resize(vertices);
    m.vertex_weights.assign(vertices, 1.0);
    m.vertex_old_tet.assign(vertices, -1);
    for (int i = 0; i <= vertices; ++i) m.vertex_offsets[i] = i;
    for (int i = 0; i < vertices; ++i) m.vertex_sources[i] = i;
    return m;
}

namespace {

std::array<Vec3, 4> corners(const TetMesh& mesh, const TetVertices& v) {
    return {mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])};
}

double abs_volume(const std::array<Vec3, 4>& p) {
    return std::abs((p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0]))) / 6.0;
}

/// Makes the overlap volumes consistent: every new tet's row sums to its
/// volume and every old tet's column to its volume, by alternating scaling
/// (Sinkhorn). Clipping slivers is accurate only to ~1e-6 relative, and
/// normalizing rows alone would let such errors break the conservation of
/// Σ V f. Only where the region kept its volume (fixed or constrained
/// boundary); elsewhere the rows are normalized as they are.
template <class Rows>
void balance_overlaps(Rows& rows, const std::vector<double>& new_volume, const std::vector<double>& old_volume) {
    double vn = 0.0, vo = 0.0;
    for (double v : new_volume) vn += v;
    for (double v : old_volume) vo += v;
    if (!(std::abs(vn - vo) <= 1e-9 * vo)) return;
    std::vector<double> col(old_volume.size());
    for (int iter = 0; iter < 50; ++iter) {
        double worst = 0.0;
        for (size_t k = 0; k < rows.size(); ++k) {
            double r = 0.0;
            for (const auto& o : rows[k]) r += o.w;
            worst = std::max(worst, std::abs(r - new_volume[k]) / new_volume[k]);
            if (r > 0.0)
                for (auto& o : rows[k]) o.w *= new_volume[k] / r;
        }
        std::fill(col.begin(), col.end(), 0.0);
        for (const auto& row : rows)
            for (const auto& o : row) col[o.old_local] += o.w;
        for (size_t i = 0; i < col.size(); ++i)
            if (col[i] > 0.0) worst = std::max(worst, std::abs(col[i] - old_volume[i]) / old_volume[i]);
        if (worst < 1e-15) break;
        for (auto& row : rows)
            for (auto& o : row)
                if (col[o.old_local] > 0.0) o.w *= old_volume[o.old_local] / col[o.old_local];
    }
}

/// Weights for a point outside the old domain (quadric smoothing, or an
/// insertion on a curved boundary face, put a boundary vertex off it).
/// Barycentric extrapolation from one old tet is unstable: the tet at such a
/// vertex is often the boundary sliver the repair was removing, and its
/// coordinates blow up normal offsets (a vertex of a twisted bar got a rest
/// position 0.02 off, a fifth of an edge, and the next step's motion of that
/// rest position inverted its tets). Instead: the affine weights of least
/// distance-weighted norm over the old vertices around p — Σ w = 1 and
/// Σ w x = p, so linear fields stay exact, spread over a neighbourhood whose
/// extent is an edge length in every direction, so no sliver dominates.
/// Falls back to the closest point of the nearest tet if the neighbourhood
/// is degenerate or the weights are not tame.
bool affine_extrapolation(const Vec3& p, const std::vector<Vec3>& x, std::vector<double>& w) {
    const size_t n = x.size();
    if (n < 4) return false;
    Eigen::Matrix<double, 4, Eigen::Dynamic> A(4, static_cast<Eigen::Index>(n));
    Eigen::VectorXd D(static_cast<Eigen::Index>(n));
    double scale = 0.0;
    for (size_t i = 0; i < n; ++i) scale = std::max(scale, (x[i] - p).norm());
    if (!(scale > 0.0)) return false;
    for (size_t i = 0; i < n; ++i) {
        const Vec3 d = (x[i] - p) / scale;
        A.col(static_cast<Eigen::Index>(i)) << d, 1.0;
        D[static_cast<Eigen::Index>(i)] = 1.0 / (d.squaredNorm() + 1e-3);
    }
    const Eigen::Matrix4d M = A * D.asDiagonal() * A.transpose();
    // M is symmetric positive semi-definite; singular when the points are
    // coplanar (no affine fit in 3D).
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
    const Eigen::Vector4d ev = eig.eigenvalues();
    if (!(ev[0] > 1e-10 * ev[3])) return false;
    const Eigen::Vector4d lambda = eig.eigenvectors() * (eig.eigenvectors().transpose() * Eigen::Vector4d(0, 0, 0, 1)).cwiseQuotient(ev);
    const Eigen::VectorXd wv = D.asDiagonal() * (A.transpose() * lambda);
    w.assign(wv.data(), wv.data() + n);
    return std::all_of(w.begin(), w.end(), [](double v) { return std::abs(v) < 2.0; });
}

/// The closest point of the tet, as clamped barycentric weights.
std::array<double, 4> closest_point_weights(const std::array<Vec3, 4>& tet, const Vec3& p) {
    const Vec3 c = closest_point_in_tet(tet, p);
    std::array<double, 4> w = barycentric_coordinates(tet, c);
    double sum = 0.0;
    for (double& x : w) sum += (x = std::clamp(x, 0.0, 1.0));
    if (sum > 0.0)
        for (double& x : w) x /= sum;
    return w;
}

/// Old vertices (old index, position at the step's start) around v: those of
/// the nearest old tet, of v's old star, and of v's two-ring now.
std::vector<std::pair<std::int32_t, Vec3>> old_neighbourhood(const TetMesh& mesh, const RemeshedRegion& region,
                                                             const Numbering& old_num, VertexId v, int nearest,
                                                             const std::vector<int>* old_star) {
    std::vector<VertexId> handles(region.old_tets[nearest].begin(), region.old_tets[nearest].end());
    if (old_star)
        for (int i : *old_star) handles.insert(handles.end(), region.old_tets[i].begin(), region.old_tets[i].end());
    std::vector<VertexId> ring, ring2;
    mesh.vertex_neighbors(v, ring);
    handles.insert(handles.end(), ring.begin(), ring.end());
    for (VertexId u : ring) {
        mesh.vertex_neighbors(u, ring2);
        handles.insert(handles.end(), ring2.begin(), ring2.end());
    }
    std::vector<std::pair<std::int32_t, Vec3>> out;
    for (VertexId u : handles) {
        if (u < 0 || u >= static_cast<VertexId>(old_num.vertex_index.size())) continue;
        const std::int32_t k = old_num.vertex_index[u];
        if (k >= 0) out.emplace_back(k, region.old_point(mesh, u));
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    out.erase(std::unique(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
              out.end());
    return out;
}

}  // namespace

void build_transfer_maps(const TetMesh& mesh, const RemeshedRegion& region, const Numbering& old_num,
                         const Numbering& new_num, TransferMaps& maps) {
    maps = TransferMaps{};
    maps.old_tets = old_num.tets;
    maps.old_vertices = old_num.vertices;
    maps.identity = false;

    // Old remeshed tets at their positions at the start of the step.
    std::vector<std::array<Vec3, 4>> old_geom(region.old_tets.size());
    std::vector<std::pair<int, std::array<Vec3, 4>>> indexed;
    indexed.reserve(region.old_tets.size());
    for (size_t i = 0; i < region.old_tets.size(); ++i) {
        for (int k = 0; k < 4; ++k) old_geom[i][k] = region.old_point(mesh, region.old_tets[i][k]);
        indexed.emplace_back(static_cast<int>(i), old_geom[i]);
    }
    const TetLocator locator(indexed);

    // Per-tet map: the kept tets 1:1, the remeshed ones by volume overlap.
    // First the overlap volumes W(k, i) of every remeshed new tet k with the
    // old remeshed tets i.
    struct Overlap {
        int old_local;
        double w;
    };
    const size_t nk = region.new_tets.size();
    std::vector<std::vector<Overlap>> rows(nk);
    std::vector<double> new_volume(nk, 0.0), old_volume(region.old_tets.size(), 0.0);
    for (size_t i = 0; i < old_geom.size(); ++i) old_volume[i] = abs_volume(old_geom[i]);
    std::vector<int> cand;
    for (size_t k = 0; k < nk; ++k) {
        const std::array<Vec3, 4> g = corners(mesh, mesh.tet(region.new_tets[k]));
        new_volume[k] = abs_volume(g);
        Vec3 lo = g[0], hi = g[0];
        for (const Vec3& p : g) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        locator.candidates(lo, hi, cand);
        for (int i : cand) {
            const double w = tet_intersection_volume(g, old_geom[i]);
            if (w > 1e-14 * new_volume[k]) rows[k].push_back({i, w});
        }
        if (rows[k].empty()) {
            // Outside the old domain (quadric smoothing moved the boundary
            // out): the old tet nearest to the centroid.
            rows[k].push_back({locator.locate((g[0] + g[1] + g[2] + g[3]) / 4.0).id, new_volume[k]});
        }
    }
    balance_overlaps(rows, new_volume, old_volume);
    std::vector<std::int32_t> changed_row(new_num.tets, -1);
    for (size_t k = 0; k < nk; ++k) changed_row[new_num.tet_index[region.new_tets[k]]] = static_cast<int>(k);
    maps.tet_offsets.reserve(new_num.tets + 1);
    maps.tet_offsets.push_back(0);
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        const int k = changed_row[new_num.tet_index[t]];
        if (k < 0) {
            maps.tet_sources.push_back(old_num.tet_index[t]);
            maps.tet_weights.push_back(1.0);
        } else {
            double total = 0.0;
            for (const Overlap& o : rows[k]) total += o.w;
            for (const Overlap& o : rows[k]) {
                maps.tet_sources.push_back(old_num.tet_index[region.old_handles[o.old_local]]);
                maps.tet_weights.push_back(o.w / total);
            }
        }
        maps.tet_offsets.push_back(static_cast<std::int32_t>(maps.tet_sources.size()));
    }

    // Per-vertex map: unmoved vertices 1:1, the moved and new ones by the old
    // tet containing them.
    std::vector<std::uint8_t> is_moved(mesh.vertex_capacity(), 0);
    for (VertexId v : region.moved_vertices) is_moved[v] = 1;
    std::unordered_map<VertexId, std::vector<int>> old_star;  // moved vertex -> old region tets at it
    for (size_t i = 0; i < region.old_tets.size(); ++i)
        for (VertexId x : region.old_tets[i])
            if (x < mesh.vertex_capacity() && is_moved[x]) old_star[x].push_back(static_cast<int>(i));
    maps.vertex_offsets.reserve(new_num.vertices + 1);
    maps.vertex_offsets.push_back(0);
    maps.vertex_old_tet.assign(new_num.vertices, -1);
    std::vector<double> hood_weights;
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v) {
        if (!mesh.vertex_alive(v)) continue;
        if (!is_moved[v] || region.old_tets.empty()) {
            maps.vertex_sources.push_back(old_num.vertex_index[v]);
            maps.vertex_weights.push_back(1.0);
        } else {
            const Vec3& p = mesh.point(v);
            auto loc = locator.locate(p);
            const TetVertices& ov = region.old_tets[loc.id];
            maps.vertex_old_tet[new_num.vertex_index[v]] = old_num.tet_index[region.old_handles[loc.id]];
            if (!loc.inside) {
                const auto it = old_star.find(v);
                const auto hood = old_neighbourhood(mesh, region, old_num, v, loc.id,
                                                    it == old_star.end() ? nullptr : &it->second);
                std::vector<Vec3> x;
                for (const auto& h : hood) x.push_back(h.second);
                if (affine_extrapolation(p, x, hood_weights)) {
                    for (size_t k = 0; k < hood.size(); ++k) {
                        if (hood_weights[k] == 0.0) continue;
                        maps.vertex_sources.push_back(hood[k].first);
                        maps.vertex_weights.push_back(hood_weights[k]);
                    }
                    maps.vertex_offsets.push_back(static_cast<std::int32_t>(maps.vertex_sources.size()));
                    continue;
                }
                loc.weights = closest_point_weights(old_geom[loc.id], p);
            }
            for (int k = 0; k < 4; ++k) {
                if (loc.weights[k] == 0.0) continue;
                maps.vertex_sources.push_back(old_num.vertex_index[ov[k]]);
                maps.vertex_weights.push_back(loc.weights[k]);
            }
        }
        maps.vertex_offsets.push_back(static_cast<std::int32_t>(maps.vertex_sources.size()));
    }
}

}  // namespace remesh

// Uniform-grid point location among tets.
#include "geometry/tet_locator.hpp"

#include "geometry/tet_intersection.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace remesh {
namespace {

using Tet = std::array<Vec3, 4>;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Point of triangle abc nearest to the origin (Ericson, Real-Time Collision
/// Detection §5.1.5, with p at the origin). Collinear triangles fall back to
/// their edges.
Vec3 closest_on_segment(const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 == 0.0) return a;
    return a + std::clamp(-a.dot(ab) / len2, 0.0, 1.0) * ab;
}

Vec3 closest_on_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a;
    const double d1 = -ab.dot(a), d2 = -ac.dot(a);
    if (d1 <= 0 && d2 <= 0) return a;
    const double d3 = -ab.dot(b), d4 = -ac.dot(b);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const double d5 = -ab.dot(c), d6 = -ac.dot(c);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double sum = va + vb + vc;
    if (!(sum > 0)) {  // collinear: the nearest of the three edges
        const Vec3 e[3] = {closest_on_segment(a, b), closest_on_segment(b, c), closest_on_segment(c, a)};
        return *std::min_element(e, e + 3, [](const Vec3& x, const Vec3& y) { return x.squaredNorm() < y.squaredNorm(); });
    }
    return a + (vb / sum) * ab + (vc / sum) * ac;
}

/// Point of tet t nearest to the origin, in t's coordinates.
Vec3 closest_to_origin(const Tet& t, bool degenerate) {
    if (!degenerate) {
        // The origin is inside iff the four sub-volumes share the tet's sign.
        const double v0 = t[1].dot(t[2].cross(t[3])), v1 = -t[0].dot(t[2].cross(t[3]));
        const double v2 = t[0].dot(t[1].cross(t[3])), v3 = -t[0].dot(t[1].cross(t[2]));
        const double s = (v0 + v1) + (v2 + v3);
        if (v0 * s >= 0 && v1 * s >= 0 && v2 * s >= 0 && v3 * s >= 0 && s != 0) return Vec3::Zero();
    }
    Vec3 best = Vec3::Constant(kInf);
    for (const auto& f : kFaceVertex) {
        const Vec3 q = closest_on_triangle(t[f[0]], t[f[1]], t[f[2]]);
        if (q.squaredNorm() < best.squaredNorm()) best = q;
    }
    return best;
}

/// t relative to p: exact differences for nearby points, so distances stay
/// accurate far from the origin.
Tet relative_to(const Tet& t, const Vec3& p) { return {t[0] - p, t[1] - p, t[2] - p, t[3] - p}; }

bool is_degenerate(const Tet& t) { return orient3d(t[0], t[1], t[2], t[3]) == 0; }

}  // namespace

Vec3 closest_point_in_tet(const std::array<Vec3, 4>& t, const Vec3& p) {
    return p + closest_to_origin(relative_to(t, p), is_degenerate(t));
}

double point_tet_distance(const std::array<Vec3, 4>& t, const Vec3& p) {
    return closest_to_origin(relative_to(t, p), is_degenerate(t)).norm();
}

TetLocator::TetLocator(const std::vector<Entry>& tets) {
    std::vector<int> order(tets.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::sort(order.begin(), order.end(), [&](int x, int y) { return tets[x].first < tets[y].first; });
    for (int i : order) {
        if (!ids_.empty() && ids_.back() == tets[i].first)
            throw std::invalid_argument("TetLocator: duplicate tet id " + std::to_string(tets[i].first));
        const Tet& t = tets[i].second;
        Box box{t[0], t[0]};
        for (const Vec3& v : t) {
            if (!v.allFinite()) throw std::invalid_argument("TetLocator: non-finite coordinate in tet " + std::to_string(tets[i].first));
            box.lo = box.lo.cwiseMin(v);
            box.hi = box.hi.cwiseMax(v);
        }
        ids_.push_back(tets[i].first);
        tets_.push_back(t);
        boxes_.push_back(box);
        degenerate_.push_back(is_degenerate(t));
    }
    if (ids_.empty()) return;

    // Cell size: the mean tet size, grown until there are at most ~4 cells
    // per tet (a sparse set in a large box would otherwise waste memory).
    bounds_ = boxes_[0];
    double mean_size = 0.0;
    for (const Box& b : boxes_) {
        bounds_.lo = bounds_.lo.cwiseMin(b.lo);
        bounds_.hi = bounds_.hi.cwiseMax(b.hi);
        mean_size += (b.hi - b.lo).maxCoeff();
    }
    mean_size /= static_cast<double>(boxes_.size());
    const Vec3 extent = bounds_.hi - bounds_.lo;
    const std::int64_t max_cells = 4 * static_cast<std::int64_t>(boxes_.size()) + 64;
    double h = mean_size > 0 ? mean_size : extent.maxCoeff();
    for (;;) {
        std::int64_t total = 1;
        for (int k = 0; k < 3; ++k) {
            const double n = h > 0 ? std::ceil(extent[k] / h) : 1.0;
            dims_[k] = static_cast<int>(std::clamp(n, 1.0, static_cast<double>(max_cells)));
            total *= dims_[k];
        }
        if (total <= max_cells) break;
        h *= 1.25;
    }
    for (int k = 0; k < 3; ++k) {
        cell_size_[k] = extent[k] / dims_[k];
        // A denormal extent overflows the inverse (inf, and 0 * inf = NaN in
        // cell_of): such an axis gets one cell.
        const double inv = extent[k] > 0 ? dims_[k] / extent[k] : 0.0;
        inv_cell_size_[k] = std::isfinite(inv) ? inv : 0.0;
    }

    // Bin each tet into every cell its box meets (counting pass, then fill),
    // so each cell's list is ascending in id.
    const int ncells = dims_[0] * dims_[1] * dims_[2];
    auto for_each_cell = [&](int t, auto&& fn) {
        const auto lo = cell_of(boxes_[t].lo), hi = cell_of(boxes_[t].hi);
        for (int k = lo[2]; k <= hi[2]; ++k)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) fn(cell_index(i, j, k));
    };
    cell_start_.assign(ncells + 1, 0);
    for (int t = 0; t < size(); ++t) for_each_cell(t, [&](int c) { ++cell_start_[c + 1]; });
    for (int c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    items_.resize(cell_start_[ncells]);
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int t = 0; t < size(); ++t) for_each_cell(t, [&](int c) { items_[fill[c]++] = t; });
}

std::array<int, 3> TetLocator::cell_of(const Vec3& p) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
        const double x = std::floor((p[k] - bounds_.lo[k]) * inv_cell_size_[k]);
        // (NaN fails both comparisons of clamp and would reach the cast.)
        c[k] = x >= 0.0 ? static_cast<int>(std::min(x, static_cast<double>(dims_[k] - 1))) : 0;
    }
    return c;
}

TetLocator::Box TetLocator::cell_box(int i, int j, int k) const {
    const Vec3 lo = bounds_.lo + Vec3(i * cell_size_[0], j * cell_size_[1], k * cell_size_[2]);
    return {lo, lo + cell_size_};
}

double TetLocator::box_distance(const Box& box, const Vec3& p) const {
    return (p - p.cwiseMax(box.lo).cwiseMin(box.hi)).norm();
}

void TetLocator::candidates(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const {
    out.clear();
    if (!lo.allFinite() || !hi.allFinite()) throw std::invalid_argument("TetLocator::candidates: non-finite box");
    if (empty()) return;
    for (int k = 0; k < 3; ++k)
        if (hi[k] < bounds_.lo[k] || lo[k] > bounds_.hi[k] || lo[k] > hi[k]) return;
    const auto clo = cell_of(lo), chi = cell_of(hi);
    for (int k = clo[2]; k <= chi[2]; ++k)
        for (int j = clo[1]; j <= chi[1]; ++j)
            for (int i = clo[0]; i <= chi[0]; ++i) {
                const int c = cell_index(i, j, k);
                for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
                    const Box& b = boxes_[items_[s]];
                    if ((b.lo.array() <= hi.array()).all() && (lo.array() <= b.hi.array()).all()) out.push_back(items_[s]);
                }
            }
    // A tet spanning several cells was found once per cell.
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    for (int& t : out) t = ids_[t];  // indices are ranks of the ids: order is kept
}

TetLocator::Location TetLocator::make_location(int index, const Vec3& p, double distance) const {
    Location loc;
    loc.id = ids_[index];
    std::array<double, 4> w{0.25, 0.25, 0.25, 0.25};  // (no barycentrics: the corners equally)
    try {
        w = barycentric_coordinates(tets_[index], p);
    } catch (const std::invalid_argument&) {
    }
    loc.inside = *std::min_element(w.begin(), w.end()) >= -kInsideTolerance;
    loc.distance = distance;
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += loc.weights[i] = std::clamp(w[i], 0.0, 1.0);
    for (double& x : loc.weights) x /= sum;  // sum >= max weight >= 1/4 > 0
    return loc;
}

bool TetLocator::find_containing(const Vec3& p, Location& loc) const {
    const auto c = cell_of(p);
    const int cell = cell_index(c[0], c[1], c[2]);
    int best = -1;
    double best_min = -kInf;
    for (int s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
        const int t = items_[s];
        const Box& b = boxes_[t];
        // A weight of -kInsideTolerance is at most that fraction of the
        // tet's height outside its face, hence just outside its box.
        const double slack = 2 * kInsideTolerance * (b.hi - b.lo).maxCoeff();
        if (degenerate_[t] || (p.array() < b.lo.array() - slack).any() || (p.array() > b.hi.array() + slack).any()) continue;
        // (p itself non-finite, or a tet flat in floating point at p: no weights.)
        std::array<double, 4> w;
        try {
            w = barycentric_coordinates(tets_[t], p);
        } catch (const std::invalid_argument&) {
            continue;
        }
        const double m = *std::min_element(w.begin(), w.end());
        if (m >= -kInsideTolerance && m > best_min) {  // ascending t: ties keep the smaller id
            best = t;
            best_min = m;
        }
    }
    if (best < 0) return false;
    loc = make_location(best, p, best_min >= 0 ? 0.0 : point_tet_distance(tets_[best], p));
    return true;
}

int TetLocator::find_nearest(const Vec3& p, double& best_distance) const {
    // Rings of cells around the cell of q, p's projection onto the grid box.
    // A cell of ring r is r cells from q's cell along some axis, hence
    // (r-1) widths from q along it, and on every axis at least as far from p
    // as q is: its distance to p is at least sqrt(|p-q|^2 + ((r-1)w)^2).
    // Stop once that exceeds the best distance found.
    const Vec3 q = p.cwiseMax(bounds_.lo).cwiseMin(bounds_.hi);
    const double outside2 = (p - q).squaredNorm();
    const auto base = cell_of(q);
    double min_width = kInf;
    for (int k = 0; k < 3; ++k)
        if (dims_[k] > 1) min_width = std::min(min_width, cell_size_[k]);
    const int max_ring = std::max({dims_[0], dims_[1], dims_[2]}) - 1;
    int best = -1;
    best_distance = kInf;
    auto visit = [&](int i, int j, int k) {
        if (box_distance(cell_box(i, j, k), p) > best_distance) return;
        const int c = cell_index(i, j, k);
        for (int s = cell_start_[c]; s < cell_start_[c + 1]; ++s) {
            const int t = items_[s];
            if (degenerate_[t] || box_distance(boxes_[t], p) > best_distance) continue;
            const double d = point_tet_distance(tets_[t], p);
            if (d < best_distance || (d == best_distance && t < best)) {
                best = t;
                best_distance = d;
            }
        }
    };
    for (int r = 0; r <= max_ring; ++r) {
        if (r >= 2) {
            const double gap = (r - 1) * min_width;
            if (outside2 + gap * gap > best_distance * best_distance) break;
        }
        const int k0 = std::max(base[2] - r, 0), k1 = std::min(base[2] + r, dims_[2] - 1);
        const int j0 = std::max(base[1] - r, 0), j1 = std::min(base[1] + r, dims_[1] - 1);
        for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j) {
                if (std::abs(k - base[2]) == r || std::abs(j - base[1]) == r) {
                    for (int i = std::max(base[0] - r, 0); i <= std::min(base[0] + r, dims_[0] - 1); ++i) visit(i, j, k);
                } else {  // interior of the ring's cube face: only the two end cells
                    if (base[0] - r >= 0) visit(base[0] - r, j, k);
                    if (r > 0 && base[0] + r < dims_[0]) visit(base[0] + r, j, k);
                }
            }
    }
    return best;
}

TetLocator::Location TetLocator::locate(const Vec3& p) const {
    if (!p.allFinite()) throw std::invalid_argument("TetLocator::locate: non-finite point");
    Location loc;
    if (empty() || find_containing(p, loc)) return loc;
    double distance = kInf;
    const int t = find_nearest(p, distance);
    return t < 0 ? loc : make_location(t, p, distance);
}

}  // namespace remesh

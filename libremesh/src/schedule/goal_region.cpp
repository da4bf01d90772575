#include "schedule/goal_region.hpp"

#include "core/parallel_util.hpp"
#include "quality/dihedral_range.hpp"

#include <remesh/parallel.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace remesh {

std::vector<TetId> tets_missing_angle_goal(const TetMesh& mesh, const QualityOptions& quality, double min_deg,
                                           double max_deg, int threads) {
    const DihedralRange range(min_deg * M_PI / 180.0, max_deg * M_PI / 180.0);
    const long n = mesh.tet_capacity();
    // One flag per slot, each written by one chunk: no dependence on threads.
    std::vector<std::uint8_t> missing(static_cast<std::size_t>(n), 0);
    par::for_chunks(n, resolve_threads(threads), [&](long begin, long end, long) {
        for (long t = begin; t < end; ++t) {
            if (!mesh.tet_alive(static_cast<TetId>(t))) continue;
            const TetVertices& v = mesh.tet(static_cast<TetId>(t));
            missing[static_cast<std::size_t>(t)] =
                !range.contains(quality, mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
        }
    });
    std::vector<TetId> out;
    for (long t = 0; t < n; ++t)
        if (missing[static_cast<std::size_t>(t)]) out.push_back(static_cast<TetId>(t));
    return out;
}

double goal_sufficient_quality(const QualityOptions& quality, double min_deg, double max_deg) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (quality.tensor || max_deg < 90.0) return inf;
    if (quality.measure != Measure::min_sine && quality.measure != Measure::biased_min_sine) return inf;
    const double bias = quality.measure == Measure::biased_min_sine ? quality.obtuse_bias : 1.0;
    const double deg = M_PI / 180.0;
    return std::max(std::sin(min_deg * deg), bias * std::sin(max_deg * deg));
}

}  // namespace remesh

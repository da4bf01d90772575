// Per-rank steps of the driver (part_state.hpp).
#include "distributed/mpi/part_state.hpp"

#include "distributed/mpi/band_improve.hpp"

#include <remesh/mesh_quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <sys/resource.h>

#include <remesh/quality.hpp>

#include <algorithm>
#include <cmath>

namespace remesh::mpi {

std::vector<std::uint8_t> interface_band(const MeshPart& part, int layers) {
    std::vector<std::uint8_t> seeds(part.mesh.points.size(), 0);
    for (const auto& f : part.interface_faces)
        for (VertexId v : f) seeds[static_cast<std::size_t>(v)] = 1;
    return tets_near(part.mesh, std::move(seeds), layers);
}

void number_new_vertices(const Comm& c, MeshPart& part) {
    long long highest = -1, fresh = 0;
    for (std::int64_t id : part.global_ids) {
        highest = std::max<long long>(highest, id);
        fresh += id == kNoGlobalId;
    }
    long long next = max(c, highest) + 1 + exclusive_sum(c, fresh);
    for (std::int64_t& id : part.global_ids)
        if (id == kNoGlobalId) id = next++;
}

DistributedQuality global_quality(const Comm& c, const MeshPart& part, const QualityOptions& quality, int threads) {
    DistributedQuality q;
    double lo = 180, hi = 0, worst = 1;
    if (!part.mesh.tets.empty()) {
        const QualitySummary s = part_quality(part, quality, threads);
        lo = s.min_dihedral_deg;
        hi = s.max_dihedral_deg;
        switch (quality.measure) {
            case Measure::min_sine: worst = s.worst_min_sine; break;
            case Measure::biased_min_sine: worst = s.worst_biased_min_sine; break;
            case Measure::volume_length: worst = s.worst_volume_length; break;
            case Measure::radius_ratio: worst = s.worst_radius_ratio; break;
            case Measure::sqrt_radius_ratio: worst = s.worst_sqrt_radius_ratio; break;
        }
    }
    q.tets = sum(c, static_cast<long long>(part.mesh.tets.size()));
    q.min_dihedral_deg = min(c, lo);
    q.max_dihedral_deg = max(c, hi);
    q.worst_quality = min(c, worst);
    return q;
}

std::pair<double, double> interior_angles(const Comm& c, const MeshPart& part, const QualityOptions& quality) {
    const std::vector<std::uint8_t> frozen = interface_band(part, 1);
    double lo = 180, hi = 0;
    const auto& p = part.mesh.points;
    for (std::size_t t = 0; t < part.mesh.tets.size(); ++t) {
        if (frozen[t]) continue;
        const TetVertices& v = part.mesh.tets[t];
        for (double a : dihedral_angles(quality, p[static_cast<std::size_t>(v[0])], p[static_cast<std::size_t>(v[1])],
                                        p[static_cast<std::size_t>(v[2])], p[static_cast<std::size_t>(v[3])])) {
            lo = std::min(lo, a * 180.0 / M_PI);
            hi = std::max(hi, a * 180.0 / M_PI);
        }
    }
    return {min(c, lo), max(c, hi)};
}

double process_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace remesh::mpi

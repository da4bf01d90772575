// Property test of the step API, through the public headers only: from the
// small test meshes (jittered), seeded random position updates — smooth
// motions of every size, rough per-vertex noise, now and then motions that
// invert tets — fed to DynamicMesher::step. Whatever the motion:
// - step throws nothing (its only documented errors are for a wrong size or
//   a non-finite coordinate, which these positions never have);
// - a step whose status says the bounds were met holds no inverted tet and
//   no dihedral angle outside the bounds, and a bounds_not_met step no
//   inverted tet either (the best *valid* mesh); only inverted_input may;
// - a mesh without inverted tets passes the consistency checker;
// - every row of the transfer maps sums to 1, with sources in range;
// - the step's repair work stays within its cap (DynamicTuning::max_step_work:
//   a step costs at most linear time in the mesh, however rough the motion).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/predicates.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using remesh::MeshData;
using remesh::Vec3;

/// splitmix64: the same numbers with every standard library (the
/// <random> distributions are implementation-defined).
struct Rng {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
    double symmetric() { return 2.0 * uniform() - 1.0; }                       // [-1, 1)
    Vec3 vec() { return {symmetric(), symmetric(), symmetric()}; }
};

double mean_edge(const MeshData& m) {
    double sum = 0;
    for (const auto& t : m.tets) sum += (m.points[t[0]] - m.points[t[1]]).norm();
    return sum / static_cast<double>(m.tets.size());
}

long inverted_tets(const MeshData& m) {
    long n = 0;
    for (const auto& t : m.tets)
        if (remesh::orient3d(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) <= 0) ++n;
    return n;
}

/// The input jittered by up to `fraction` of an edge; less if that folds it.
MeshData jittered(MeshData m, Rng& rng, double fraction) {
    const double h = mean_edge(m);
    for (;; fraction *= 0.5) {
        MeshData j = m;
        for (Vec3& p : j.points) p += fraction * h * rng.vec();
        if (inverted_tets(j) == 0) return j;
    }
}

/// The next positions: a smooth motion (a twist and a bend about the
/// centroid, in units of the mesh's size) of random size, plus per-vertex
/// noise; one step in six rough enough to invert tets.
std::vector<Vec3> next_positions(const MeshData& m, Rng& rng, double h) {
    Vec3 lo = m.points.front(), hi = lo, center = Vec3::Zero();
    for (const Vec3& x : m.points) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x), center += x;
    center /= static_cast<double>(m.points.size());
    const double size = (hi - lo).norm();
    const double amplitude = 0.15 * rng.uniform();
    const bool rough = rng.next() % 6 == 0;
    const Vec3 axis = rng.vec().normalized();
    const Vec3 bend = rng.vec();
    std::vector<Vec3> p = m.points;
    for (Vec3& x : p) {
        const Vec3 r = (x - center) / size;
        const double t = r.dot(axis);
        x = center + size * (Eigen::AngleAxisd(amplitude * t, axis) * r + amplitude * t * t * bend);
        x += (rough ? 0.3 : 0.02) * h * rng.vec();
    }
    return p;
}

/// The largest |row sum - 1| of a compressed-row map (one assertion per map,
/// not per row).
double row_sum_error(const std::vector<std::int32_t>& offsets, const std::vector<double>& weights) {
    double worst = 0;
    for (std::size_t r = 0; r + 1 < offsets.size(); ++r) {
        double sum = 0.0;
        for (int e = offsets[r]; e < offsets[r + 1]; ++e) sum += weights[static_cast<std::size_t>(e)];
        worst = std::max(worst, std::abs(sum - 1.0));
    }
    return worst;
}

bool in_range(const std::vector<std::int32_t>& sources, int n) {
    for (const std::int32_t s : sources)
        if (s < 0 || s >= n) return false;
    return true;
}

void check_maps(const remesh::StepResult& r) {
    const remesh::TransferMaps& t = r.transfer;
    if (t.identity) return;
    REQUIRE(t.tet_offsets.size() == r.mesh.tets.size() + 1);
    REQUIRE(t.vertex_offsets.size() == r.mesh.points.size() + 1);
    REQUIRE(in_range(t.tet_sources, t.old_tets));
    REQUIRE(in_range(t.vertex_sources, t.old_vertices));
    REQUIRE(row_sum_error(t.tet_offsets, t.tet_weights) <= 1e-12);
    REQUIRE(row_sum_error(t.vertex_offsets, t.vertex_weights) <= 1e-12);
}

void check_step(const remesh::StepResult& r, const remesh::DynamicOptions& o, long tets_before) {
    const long inverted = inverted_tets(r.mesh);
    INFO("status " << remesh::step_status_name(r.status) << ", " << inverted << " inverted tets, dihedral "
                   << r.stats.min_dihedral << "-" << r.stats.max_dihedral);
    if (r.status != remesh::StepStatus::inverted_input) REQUIRE(inverted == 0);
    if (r.status == remesh::StepStatus::unchanged || r.status == remesh::StepStatus::repaired) {
        REQUIRE(r.stats.min_dihedral >= o.min_dihedral);
        REQUIRE(r.stats.max_dihedral <= o.max_dihedral);
    }
    if (inverted == 0) {
        const remesh::CheckReport report = remesh::check_mesh(remesh::TetMesh::from_data(r.mesh));
        INFO(report.to_string());
        REQUIRE(report.ok());
    }
    check_maps(r);
    // The cap is checked before each ImproveTet round and topological pass,
    // so one pass over A (at most the mesh: max_tet_growth) may overshoot it.
    REQUIRE(static_cast<double>(r.stats.repair_work) <=
            (o.advanced.max_step_work + o.advanced.max_tet_growth) * static_cast<double>(tets_before));
}

}  // namespace

TEST_CASE("DynamicMesher property: seeded random motions keep the step guarantees", "[dynamic][property]") {
    // One seed per mesh, and as many steps as keep the test within seconds
    // (once a step ends inverted, the next ones grow the mesh and slow down).
    // cube1k's steps 6 and 7 are rough: 118 tets left inverted, then per-vertex
    // noise on top of them (115 s for step 7 before the repair's work cap, 2 s
    // with it).
    const auto [name, seed, steps] =
        GENERATE(table<std::string, std::uint64_t, int>({{"cube1k", 1, 7}, {"rand1", 2, 5}, {"octopus", 3, 2}}));
    INFO(name << ", seed " << seed);
    Rng rng{seed * 0x100000001b3ULL};
    const MeshData input = jittered(remesh::read_mesh(remesh::test::data_path(name + ".node")), rng, 0.1);
    remesh::DynamicOptions o;
    o.max_substeps = 1 + static_cast<int>(rng.next() % 8);
    remesh::DynamicMesher mesher(input, o);
    const double h = mean_edge(input);
    for (int step = 1; step <= steps; ++step) {
        INFO("step " << step);
        remesh::StepResult r;
        const long tets_before = static_cast<long>(mesher.mesh().tets.size());
        REQUIRE_NOTHROW(r = mesher.step(next_positions(mesher.mesh(), rng, h)));
        check_step(r, o, tets_before);
    }
}

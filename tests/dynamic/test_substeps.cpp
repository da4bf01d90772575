// Safe sub-steps of the dynamic step, the cubic collapse fraction behind
// them, composed transfer maps, the work cap, and the extrapolated vertex map
// of boundary vertices outside the old domain.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"
#include "support/transfer_checks.hpp"

#include "dynamic/safe_fraction.hpp"
#include "dynamic/transfer_maps.hpp"

#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

using namespace remesh;

namespace {

MeshData bar(int n) { return test::kuhn_bar(n); }

Vec3 twisted(const Vec3& rest, double degrees, double x_fixed) {
    return test::twisted_bar_point(rest, degrees, x_fixed);
}

double signed_volume(const MeshData& m, size_t t) {
    const auto& v = m.tets[t];
    return (m.points[v[1]] - m.points[v[0]]).dot((m.points[v[2]] - m.points[v[0]]).cross(m.points[v[3]] - m.points[v[0]])) / 6.0;
}

long inverted(const MeshData& m) {
    long n = 0;
    for (size_t t = 0; t < m.tets.size(); ++t) n += signed_volume(m, t) <= 0.0;
    return n;
}

}  // namespace

TEST_CASE("VolumeCubic: coefficients reproduce the signed volume along the path", "[dynamic][substeps]") {
    const std::array<Vec3, 4> p{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.2, 0.3, 1)};
    const std::array<Vec3, 4> d{Vec3(0.1, -0.2, 0.3), Vec3(-0.4, 0.5, 0.1), Vec3(0.3, 0.2, -0.6), Vec3(0.7, -0.1, -1.9)};
    const VolumeCubic v = VolumeCubic::of(p, d);
    for (double t : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
        std::array<Vec3, 4> x;
        for (int k = 0; k < 4; ++k) x[k] = p[k] + t * d[k];
        const double six_v = (x[1] - x[0]).dot((x[2] - x[0]).cross(x[3] - x[0]));
        REQUIRE(v(t) == Approx(six_v).margin(1e-14));
    }
}

TEST_CASE("first_crossing: the first root of the interval, not a later one", "[dynamic][substeps]") {
    // The apex falls through the base plane z = 0 at t = 0.25 (linear volume).
    const std::array<Vec3, 4> p{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0.2, 0.2, 1)};
    std::array<Vec3, 4> d{Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3(0, 0, -4)};
    REQUIRE(first_crossing(VolumeCubic::of(p, d), 0.0) == Approx(0.25).margin(1e-9));
    // Half the volume is kept until t = 0.125.
    const VolumeCubic v = VolumeCubic::of(p, d);
    REQUIRE(first_crossing(v, 0.5 * v.c[0]) == Approx(0.125).margin(1e-9));
    // Moving away: no crossing on (0, 1].
    d[3] = Vec3(0, 0, 1);
    REQUIRE(first_crossing(VolumeCubic::of(p, d), 0.0) > 1.0);
    // A cubic that dips below zero and comes back up inside (0, 1): the
    // coefficients of (t - 0.3)(t - 0.6)(t - 2) scaled positive at 0.
    VolumeCubic c;
    c.c[0] = -0.3 * 0.6 * 2.0 * -1.0;  // 0.36
    c.c[1] = -(0.3 * 0.6 + 0.3 * 2.0 + 0.6 * 2.0);
    c.c[2] = 0.3 + 0.6 + 2.0;
    c.c[3] = -1.0;
    // (-(t-0.3)(t-0.6)(t-2)) is positive at 0, zero at 0.3, negative until 0.6.
    REQUIRE(c(0.0) > 0.0);
    REQUIRE(first_crossing(c, 0.0) == Approx(0.3).margin(1e-9));
}

TEST_CASE("compose_transfer_maps: the product of two steps' maps", "[dynamic][substeps]") {
    // 2 old vertices -> 3 middle -> 2 new.
    TransferMaps a;
    a.old_tets = 1, a.old_vertices = 2, a.identity = false;
    a.tet_offsets = {0, 1}, a.tet_sources = {0}, a.tet_weights = {1.0};
    a.vertex_offsets = {0, 1, 2, 4}, a.vertex_sources = {0, 1, 0, 1}, a.vertex_weights = {1.0, 1.0, 0.25, 0.75};
    a.vertex_old_tet = {-1, -1, 0};
    TransferMaps b;
    b.old_tets = 1, b.old_vertices = 3, b.identity = false;
    b.tet_offsets = {0, 1}, b.tet_sources = {0}, b.tet_weights = {1.0};
    b.vertex_offsets = {0, 2, 3}, b.vertex_sources = {0, 2}, b.vertex_weights = {0.5, 0.5};
    b.vertex_sources.push_back(1), b.vertex_weights.push_back(1.0);
    b.vertex_old_tet = {0, -1};
    const TransferMaps c = compose_transfer_maps(a, b);
    REQUIRE(c.old_vertices == 2);
    REQUIRE(c.vertex_offsets == std::vector<std::int32_t>{0, 2, 3});
    REQUIRE(c.vertex_sources == std::vector<std::int32_t>{0, 1, 1});
    REQUIRE(c.vertex_weights[0] == Approx(0.5 + 0.5 * 0.25));
    REQUIRE(c.vertex_weights[1] == Approx(0.5 * 0.75));
    REQUIRE(c.vertex_weights[2] == 1.0);
    REQUIRE(c.vertex_old_tet == std::vector<std::int32_t>{0, -1});
    REQUIRE(!c.identity);
    // Identity on either side returns the other.
    const TransferMaps id = identity_transfer(1, 2);
    REQUIRE(compose_transfer_maps(id, a).vertex_weights == a.vertex_weights);
    REQUIRE_THROWS_AS(compose_transfer_maps(a, a), std::logic_error);  // 3 rows, 2 old vertices
}

TEST_CASE("DynamicMesher: a step that would invert tets goes in safe sub-steps", "[dynamic][substeps]") {
    DynamicOptions o;
    o.check_each_step = true;
    const MeshData input = bar(4);
    DynamicMesher mesher(input, o);
    std::vector<Vec3> rest = mesher.mesh().points, pos(rest.size());
    // A poke: the interior vertex nearest the bar's centre is pushed two
    // cells sideways in one step. On the straight-line move its star passes
    // through zero volume (checked below: the cubic of some tet has a root
    // in (0, 1]), so one sub-step could not be safe.
    pos = rest;
    size_t poked = 0;
    for (size_t i = 0; i < rest.size(); ++i)
        if ((rest[i] - Vec3(1.5, 0.5, 0.5)).norm() < (rest[poked] - Vec3(1.5, 0.5, 0.5)).norm()) poked = i;
    pos[poked] += Vec3(0.0, 0.4, 0.1);
    {
        const TetMesh m = TetMesh::from_data(mesher.mesh());
        std::vector<Vec3> d(pos.size());
        for (size_t i = 0; i < pos.size(); ++i) d[i] = pos[i] - rest[i];
        REQUIRE(first_collapse(m, d, 0.0, 1).fraction <= 1.0);
    }
    const StepResult r = mesher.step(pos);
    INFO("status " << step_status_name(r.status) << ", sub-steps " << r.stats.substeps);
    REQUIRE(r.stats.substeps > 1);
    REQUIRE(r.stats.substeps <= o.max_substeps);
    REQUIRE(r.stats.inverted_after == 0);
    REQUIRE(inverted(r.mesh) == 0);
    REQUIRE(check_mesh(TetMesh::from_data(r.mesh)).ok());
    REQUIRE((r.status == StepStatus::repaired || r.status == StepStatus::bounds_not_met));
    // The maps go from the step's old numbering to the new one, composed
    // over the sub-steps: partitions of unity of the right shapes, and the
    // vertex map takes the given positions to the new ones (the targets of
    // new vertices are carried by the same weights).
    const TransferMaps& T = r.transfer;
    REQUIRE(T.old_vertices == static_cast<int>(input.points.size()));
    REQUIRE(T.old_tets == static_cast<int>(input.tets.size()));
    REQUIRE(T.vertex_offsets.size() == r.mesh.points.size() + 1);
    REQUIRE(T.tet_offsets.size() == r.mesh.tets.size() + 1);
    test::require_rows_sum_to_one(T.vertex_offsets, T.vertex_weights);
    test::require_rows_sum_to_one(T.tet_offsets, T.tet_weights);
    const std::vector<Vec3> x = transfer_vertex_field(T, pos);
    for (size_t v = 0; v < x.size(); ++v) REQUIRE((x[v] - r.mesh.points[v]).norm() < 1e-9);
    // Same input, same output.
    DynamicMesher again(input, o);
    const StepResult r2 = again.step(pos);
    REQUIRE(r2.mesh.points == r.mesh.points);
    REQUIRE(r2.mesh.tets == r.mesh.tets);
    REQUIRE(r2.stats.substeps == r.stats.substeps);
}

TEST_CASE("DynamicMesher: valid targets are taken in one sub-step, whatever the straight line crosses",
          "[dynamic][substeps]") {
    // A rigid half turn about the bar's axis: on the straight line every
    // point passes through the axis at t = 1/2, where every tet is flat, but
    // at the targets every tet is the same as before. A simulator's own step
    // is like this — valid at its end — and must come back as given.
    DynamicOptions o;
    o.check_each_step = true;
    DynamicMesher mesher(bar(4), o);
    const MeshData input = mesher.mesh();
    std::vector<Vec3> pos(input.points.size());
    for (size_t i = 0; i < pos.size(); ++i) {
        const Vec3& p = input.points[i];
        pos[i] = Vec3(p.x(), 1.0 - p.y(), 1.0 - p.z());
    }
    {
        const TetMesh m = TetMesh::from_data(input);
        std::vector<Vec3> d(pos.size());
        for (size_t i = 0; i < pos.size(); ++i) d[i] = pos[i] - input.points[i];
        REQUIRE(first_collapse(m, d, 0.0, 1).fraction <= 1.0);
    }
    const StepResult r = mesher.step(pos);
    REQUIRE(r.stats.substeps == 1);
    REQUIRE(r.status == StepStatus::unchanged);
    REQUIRE(r.mesh.tets == input.tets);
    REQUIRE(r.mesh.points == pos);
}

TEST_CASE("DynamicMesher: with one sub-step an inverting motion ends inverted_input, in bounded time",
          "[dynamic][substeps]") {
    DynamicOptions o;
    o.max_substeps = 1;
    DynamicMesher mesher(bar(4), o);
    std::vector<Vec3> rest = mesher.mesh().points, pos(rest.size());
    // A mirror image: every tet inverted, nothing any repair could undo.
    for (size_t i = 0; i < rest.size(); ++i) pos[i] = Vec3(3.0 - rest[i].x(), rest[i].y(), rest[i].z());
    const auto t0 = std::chrono::steady_clock::now();
    const StepResult r = mesher.step(pos);
    REQUIRE(r.stats.substeps == 1);
    REQUIRE(r.status == StepStatus::inverted_input);
    REQUIRE(r.stats.inverted_after > 0);
    REQUIRE(r.stats.inverted_after == inverted(r.mesh));
    // The work cap: the repair does not grow the mesh beyond max_tet_growth.
    REQUIRE(r.stats.tets <= static_cast<long>(std::ceil(o.advanced.max_tet_growth * 1.1 * bar(4).tets.size())) + 64);
    // (Generous: this is a bound against spinning, not a timing test.)
    REQUIRE(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 120.0);
}

TEST_CASE("DynamicMesher: a long twist and back never holds an inverted tet", "[dynamic][substeps]") {
    // Half a turn in 12 steps and back, fixed quarter, as `remesh deform`
    // drives it (the Kuhn bar has only four cells along its length; the
    // README's full turn of bar_delaunay is tests/cli/deform_matrix.sh).
    DynamicOptions o;
    DynamicMesher mesher(bar(4), o);
    std::vector<Vec3> rest = mesher.mesh().points;
    std::vector<std::uint8_t> fixed(rest.size());
    for (size_t i = 0; i < rest.size(); ++i) fixed[i] = rest[i].x() <= 0.75;
    mesher.set_fixed(fixed);
    long substeps = 0;
    for (int k = 1; k <= 24; ++k) {
        INFO("step " << k);
        const double s = k <= 12 ? k / 12.0 : (24 - k) / 12.0;
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 180.0 * s, 0.75);
        const StepResult r = mesher.step(pos);
        REQUIRE(r.stats.inverted_after == 0);
        REQUIRE(inverted(r.mesh) == 0);
        REQUIRE(r.status != StepStatus::inverted_input);
        // Every point is a corner of some tet (a simulator's vertex of no
        // tet would have no mass).
        std::vector<char> used(r.mesh.points.size(), 0);
        for (const auto& t : r.mesh.tets)
            for (int v : t) used[static_cast<size_t>(v)] = 1;
        REQUIRE(std::count(used.begin(), used.end(), 0) == 0);
        substeps += r.stats.substeps;
        if (!r.transfer.identity) rest = transfer_vertex_field(r.transfer, rest);
    }
    REQUIRE(substeps >= 24);
}

TEST_CASE("DynamicMesher: without transfer maps a remeshing step is not reported as identity",
          "[dynamic][substeps]") {
    DynamicOptions o;
    o.transfer_maps = false;
    DynamicMesher mesher(bar(3), o);
    std::vector<Vec3> rest = mesher.mesh().points, pos(rest.size());
    for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 200.0, 0.0);
    const StepResult r = mesher.step(pos);
    REQUIRE(r.status != StepStatus::unchanged);
    REQUIRE(!r.transfer.identity);
    REQUIRE(r.transfer.vertex_offsets.empty());
    REQUIRE(r.transfer.tet_offsets.empty());
}

TEST_CASE("DynamicMesher: sub-step options are validated", "[dynamic][substeps]") {
    DynamicOptions o;
    o.max_substeps = 0;
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
    o = DynamicOptions{};
    o.advanced.substep_margin = 1.0;
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
    o = DynamicOptions{};
    o.advanced.max_tet_growth = 0.5;
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
    o = DynamicOptions{};
    o.advanced.max_step_work = 0.0;
    REQUIRE_THROWS_WITH(validate_dynamic_options(o), Catch::Contains("max_step_work"));
    o.advanced.max_step_work = std::numeric_limits<double>::infinity();
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
    o = DynamicOptions{};
    o.boundary.flip_angle = 95;
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
    o = DynamicOptions{};
    o.advanced.min_volume_length = -0.1;
    REQUIRE_THROWS_WITH(validate_dynamic_options(o), Catch::Contains("min_volume_length"));
    o.advanced.min_volume_length = 1.0;
    REQUIRE_THROWS_AS(validate_dynamic_options(o), OptionError);
}

TEST_CASE("DynamicMesher: in the hausdorff mode, tets the bounded repair leaves bad are repaired with the bound relaxed",
          "[dynamic][substeps][hausdorff]") {
    // Half a turn of cube1k in 10 steps, the low quarter clamped (`remesh
    // deform --steps 10 --angle 180 --boundary hausdorff --prepare none`):
    // within ε = 1e-3 the repairs leave tets out of the bounds in three steps,
    // which then shrink the sub-steps until the cap inverts them. Relaxed,
    // every step ends in the bounds; a step without a relaxation keeps ε.
    DynamicOptions o;
    o.boundary.mode = BoundaryMode::hausdorff;
    o.boundary.hausdorff = 1e-3;
    o.check_each_step = true;
    DynamicMesher mesher(read_mesh(test::data_path("cube1k.node")), o);
    std::vector<Vec3> rest = mesher.mesh().points;
    auto twist = [](const Vec3& x, double degrees) {
        const double w = std::clamp((x.x() - 0.25) / 0.75, 0.0, 1.0);
        const Vec3 c(x.x(), 0.5, 0.5);
        return Vec3(c + Eigen::AngleAxisd(w * degrees * M_PI / 180.0, Vec3::UnitX()) * (x - c));
    };
    std::vector<std::uint8_t> fixed(rest.size());
    for (size_t i = 0; i < rest.size(); ++i) fixed[i] = rest[i].x() <= 0.25;
    mesher.set_fixed(fixed);
    long relaxed = 0;
    for (int k = 1; k <= 10; ++k) {
        INFO("step " << k);
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) pos[i] = twist(rest[i], 18.0 * k);
        const StepResult r = mesher.step(pos);
        REQUIRE(r.stats.inverted_after == 0);
        REQUIRE(inverted(r.mesh) == 0);
        REQUIRE(r.stats.bad_tets_after == 0);
        relaxed += r.stats.bound_relaxed_tets;
        if (r.stats.bound_relaxed_tets == 0 && r.stats.surface.active)
            REQUIRE(r.stats.surface.hausdorff() <= r.stats.surface.bound * (1 + 1e-9));
        // New vertices' rest positions: the twist's exact inverse at them.
        if (!r.transfer.identity) {
            rest.resize(r.mesh.points.size());
            for (size_t i = 0; i < rest.size(); ++i) rest[i] = twist(r.mesh.points[i], -18.0 * k);
        }
    }
    REQUIRE(relaxed > 0);  // the motion exercises the relaxation
}

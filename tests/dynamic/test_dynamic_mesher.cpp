#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/predicates.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace remesh;

namespace {

// A 3 x 1 x 1 bar of Kuhn cubes (6n^3 · 3 tets).
MeshData bar(int n) { return test::kuhn_bar(n); }

Vec3 twisted(const Vec3& rest, double degrees, double x_fixed) {
    return test::twisted_bar_point(rest, degrees, x_fixed);
}

double signed_volume(const MeshData& m, int t) {
    const auto& v = m.tets[t];
    return (m.points[v[1]] - m.points[v[0]]).dot((m.points[v[2]] - m.points[v[0]]).cross(m.points[v[3]] - m.points[v[0]])) / 6.0;
}

double dihedral_extreme(const MeshData& m, bool want_min) {
    double best = want_min ? 180.0 : 0.0;
    for (const auto& v : m.tets) {
        const auto a = dihedral_angles(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
        for (double x : a) best = want_min ? std::min(best, x * 180 / M_PI) : std::max(best, x * 180 / M_PI);
    }
    return best;
}

}  // namespace

TEST_CASE("DynamicMesher: transfer maps are partitions of unity and conserve integrals", "[dynamic]") {
    DynamicOptions o;
    // Both modes keep the domain exactly (constrained: only flat facets and
    // straight ridges slide): conservation must be exact.
    o.boundary.mode = GENERATE(BoundaryMode::fixed, BoundaryMode::constrained);
    o.min_dihedral = 15;
    o.max_dihedral = 160;
    o.check_each_step = true;
    const MeshData input = bar(4);
    DynamicMesher mesher(input, o);
    std::vector<Vec3> rest = mesher.mesh().points;
    // A piecewise-constant field with structure (not constant): tet index parity + x.
    std::vector<double> field(mesher.mesh().tets.size());
    for (size_t t = 0; t < field.size(); ++t) field[t] = (t % 2) + mesher.mesh().points[mesher.mesh().tets[t][0]].x();
    long repaired_steps = 0;
    for (int step = 1; step <= 12; ++step) {
        INFO("step " << step);
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 15.0 * step, 0.0);
        // Integral of the field over the mesh at the given positions, before repair.
        const MeshData before_mesh = [&] {
            MeshData m = mesher.mesh();
            m.points = pos;
            return m;
        }();
        double integral_before = 0.0;
        for (size_t t = 0; t < field.size(); ++t) integral_before += signed_volume(before_mesh, t) * field[t];

        StepResult r = mesher.step(pos);
        const MeshData& m = r.mesh;
        const TransferMaps& T = r.transfer;
        REQUIRE(T.tet_offsets.size() == m.tets.size() + 1);
        REQUIRE(T.vertex_offsets.size() == m.points.size() + 1);
        REQUIRE(T.old_tets == static_cast<int>(field.size()));
        for (size_t j = 0; j < m.tets.size(); ++j) {
            double s = 0.0;
            for (int e = T.tet_offsets[j]; e < T.tet_offsets[j + 1]; ++e) {
                REQUIRE(T.tet_weights[e] > 0.0);
                REQUIRE(T.tet_sources[e] >= 0);
                REQUIRE(T.tet_sources[e] < T.old_tets);
                s += T.tet_weights[e];
            }
            REQUIRE(s == Approx(1.0).epsilon(1e-12));
            REQUIRE(signed_volume(m, j) > 0.0);
        }
        for (size_t v = 0; v < m.points.size(); ++v) {
            double s = 0.0;
            for (int e = T.vertex_offsets[v]; e < T.vertex_offsets[v + 1]; ++e) {
                REQUIRE(T.vertex_weights[e] >= 0.0);
                REQUIRE(T.vertex_weights[e] <= 1.0);
                s += T.vertex_weights[e];
            }
            REQUIRE(s == Approx(1.0).epsilon(1e-12));
        }
        // A constant field is reproduced exactly.
        const std::vector<double> ones = transfer_tet_field(T, std::vector<double>(T.old_tets, 1.0));
        for (double x : ones) REQUIRE(x == Approx(1.0).epsilon(1e-12));
        // The integral of a per-tet field is conserved (the domain is unchanged).
        const std::vector<double> moved = transfer_tet_field(T, field);
        double integral_after = 0.0;
        for (size_t t = 0; t < moved.size(); ++t) integral_after += signed_volume(m, t) * moved[t];
        REQUIRE(integral_after == Approx(integral_before).epsilon(1e-10));
        // Barycentric weights reproduce linear fields: the positions themselves.
        const std::vector<Vec3> x = transfer_vertex_field(T, pos);
        for (size_t v = 0; v < m.points.size(); ++v) REQUIRE((x[v] - m.points[v]).norm() < 1e-10);
        // Rest positions carried by the vertex map keep the motion a function of the material.
        rest = transfer_vertex_field(T, rest);
        field = moved;
        REQUIRE(r.stats.inverted_after == 0);
        if (r.status == StepStatus::repaired) {
            ++repaired_steps;
            REQUIRE(r.stats.remeshed_volume > 0.0);
            REQUIRE(r.stats.remeshed_volume_topological <= r.stats.remeshed_volume + 1e-15);
            REQUIRE(dihedral_extreme(m, true) >= 15.0 - 1e-9);
            REQUIRE(dihedral_extreme(m, false) <= 160.0 + 1e-9);
        }
        if (r.status == StepStatus::unchanged) {
            REQUIRE(T.identity);
            REQUIRE(r.stats.remeshed_volume == 0.0);
        }
        REQUIRE(r.stats.cumulative_remeshed_volume == Approx(mesher.cumulative_remeshed_volume()));
    }
    REQUIRE(repaired_steps > 0);  // the motion really broke tets
}

TEST_CASE("DynamicMesher: fixed vertices stay; the tets between them only with keep_fixed_tets", "[dynamic]") {
    DynamicOptions o;  // defaults: quadric boundary, 10-170 degrees
    o.check_each_step = true;
    o.keep_fixed_tets = GENERATE(true, false);
    INFO("keep_fixed_tets " << o.keep_fixed_tets);
    DynamicMesher mesher(bar(4), o);
    std::vector<Vec3> rest = mesher.mesh().points;
    auto fixed_of = [&](const std::vector<Vec3>& r) {
        std::vector<std::uint8_t> f(r.size());
        for (size_t i = 0; i < r.size(); ++i) f[i] = r[i].x() <= 0.75 + 1e-12;
        return f;
    };
    // Tets of the frozen quarter, as sets of positions (vertex ids change).
    auto frozen_tets = [&](const MeshData& m, const std::vector<std::uint8_t>& f) {
        std::multiset<std::array<double, 12>> s;
        for (const auto& v : m.tets) {
            if (!(f[v[0]] && f[v[1]] && f[v[2]] && f[v[3]])) continue;
            std::array<std::array<double, 3>, 4> p;
            for (int k = 0; k < 4; ++k) p[k] = {m.points[v[k]].x(), m.points[v[k]].y(), m.points[v[k]].z()};
            std::sort(p.begin(), p.end());
            std::array<double, 12> key;
            for (int k = 0; k < 12; ++k) key[k] = p[k / 3][k % 3];
            s.insert(key);
        }
        return s;
    };
    mesher.set_fixed(fixed_of(rest));
    const auto frozen0 = frozen_tets(mesher.mesh(), mesher.fixed());
    REQUIRE(!frozen0.empty());
    for (int step = 1; step <= 20; ++step) {
        INFO("step " << step);
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 10.0 * step, 0.75);
        StepResult r = mesher.step(pos);
        // Fixed vertices stay where the caller put them and keep their flag.
        for (size_t i = 0; i < r.mesh.points.size(); ++i)
            if (r.fixed[i]) {
                bool found = false;
                for (const Vec3& p : pos) found = found || (p - r.mesh.points[i]).norm() == 0.0;
                REQUIRE(found);
            }
        if (o.keep_fixed_tets) REQUIRE(frozen_tets(r.mesh, r.fixed) == frozen0);
        if (r.stats.inverted_before == 0) REQUIRE(r.stats.inverted_after == 0);
        if (r.stats.inverted_after > 0) REQUIRE(r.status == StepStatus::inverted_input);
        if (r.status == StepStatus::repaired || r.status == StepStatus::unchanged) {
            REQUIRE(dihedral_extreme(r.mesh, true) >= 10.0 - 1e-9);
            REQUIRE(dihedral_extreme(r.mesh, false) <= 170.0 + 1e-9);
        }
        rest = transfer_vertex_field(r.transfer, rest);
        std::vector<std::uint8_t> f = fixed_of(rest);
        for (size_t i = 0; i < f.size(); ++i) f[i] = f[i] || r.fixed[i];
        mesher.set_fixed(f);
    }
}

TEST_CASE("DynamicMesher: a bad tet between fixed vertices is flipped away unless keep_fixed_tets", "[dynamic]") {
    // A clamped region whose own tets leave the bounds: an interior vertex
    // of the clamp pushed most of the way to the far face of one of its
    // tets. Nothing there can be smoothed; only flips of tets between fixed
    // vertices can repair it.
    MeshData m = bar(8);  // Kuhn cells 0.375 x 0.125 x 0.125
    const int centre = [&] {  // inside the clamp x <= 0.75, with all its neighbours
        for (size_t i = 0; i < m.points.size(); ++i)
            if ((m.points[i] - Vec3(0.375, 0.5, 0.5)).norm() < 1e-12) return static_cast<int>(i);
        return -1;
    }();
    REQUIRE(centre >= 0);
    const auto star_tet = std::find_if(m.tets.begin(), m.tets.end(), [&](const auto& v) {
        return std::find(v.begin(), v.end(), centre) != v.end();
    });
    Vec3 far_face = Vec3::Zero();
    for (int x : *star_tet)
        if (x != centre) far_face += m.points[x] / 3.0;
    m.points[centre] += 0.85 * (far_face - m.points[centre]);
    REQUIRE(dihedral_extreme(m, true) < 10.0);
    for (size_t t = 0; t < m.tets.size(); ++t) REQUIRE(signed_volume(m, static_cast<int>(t)) > 0.0);
    std::vector<std::uint8_t> fixed(m.points.size());
    for (size_t i = 0; i < m.points.size(); ++i) fixed[i] = m.points[i].x() <= 0.75 + 1e-12;

    DynamicOptions o;
    o.check_each_step = true;
    o.keep_fixed_tets = GENERATE(false, true);
    INFO("keep_fixed_tets " << o.keep_fixed_tets);
    DynamicMesher mesher(m, o);
    mesher.set_fixed(fixed);
    const StepResult r = mesher.step(m.points);
    REQUIRE(r.stats.inverted_after == 0);
    for (size_t i = 0; i < r.mesh.points.size(); ++i)
        if (r.fixed[i]) REQUIRE(std::find(m.points.begin(), m.points.end(), r.mesh.points[i]) != m.points.end());
    if (o.keep_fixed_tets) {
        REQUIRE(dihedral_extreme(r.mesh, true) < 10.0);
    } else {
        REQUIRE(r.status == StepStatus::repaired);
        REQUIRE(dihedral_extreme(r.mesh, true) >= 10.0 - 1e-9);
        REQUIRE(dihedral_extreme(r.mesh, false) <= 170.0 + 1e-9);
    }
}

TEST_CASE("DynamicMesher: same input, same output", "[dynamic]") {
    auto run = [] {
        DynamicMesher mesher(bar(3));
        std::vector<Vec3> rest = mesher.mesh().points;
        StepResult r;
        for (int step = 1; step <= 6; ++step) {
            std::vector<Vec3> pos(rest.size());
            for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 30.0 * step, 0.0);
            r = mesher.step(pos);
            rest = transfer_vertex_field(r.transfer, rest);
        }
        return r;
    };
    const StepResult a = run(), b = run();
    REQUIRE(a.mesh.tets == b.mesh.tets);
    REQUIRE(a.mesh.points == b.mesh.points);
    REQUIRE(a.transfer.tet_weights == b.transfer.tet_weights);
    REQUIRE(a.stats.cumulative_remeshed_volume == b.stats.cumulative_remeshed_volume);
}

TEST_CASE("DynamicMesher: schedule none only measures", "[dynamic]") {
    DynamicOptions o;
    o.schedule = DynamicSchedule::none;
    DynamicMesher mesher(bar(3), o);
    std::vector<Vec3> rest = mesher.mesh().points, pos(rest.size());
    for (size_t i = 0; i < rest.size(); ++i) pos[i] = twisted(rest[i], 150.0, 0.0);
    StepResult r = mesher.step(pos);
    REQUIRE(r.stats.bad_tets_before > 0);
    REQUIRE(r.stats.bad_tets_after == r.stats.bad_tets_before);
    REQUIRE(r.mesh.tets == mesher.mesh().tets);
    REQUIRE(r.transfer.identity);
    REQUIRE(r.status == StepStatus::bounds_not_met);
    REQUIRE(r.stats.remeshed_volume == 0.0);
}

TEST_CASE("DynamicMesher: bad calls are rejected with a clear error", "[dynamic]") {
    DynamicMesher mesher(bar(2));
    const size_t n = mesher.mesh().points.size();
    REQUIRE_THROWS_AS(mesher.step(std::vector<Vec3>(n - 1, Vec3::Zero())), OptionError);
    std::vector<Vec3> p = mesher.mesh().points;
    p[3].y() = std::nan("");
    REQUIRE_THROWS_AS(mesher.step(p), OptionError);
    REQUIRE(mesher.mesh().points[3].allFinite());  // nothing was moved
    REQUIRE_THROWS_AS(mesher.set_fixed(static_cast<int>(n), true), OptionError);
    DynamicOptions o;
    o.min_dihedral = 80;
    REQUIRE_THROWS_AS(DynamicMesher(bar(2), o), OptionError);
    o = DynamicOptions{};
    o.advanced.max_rounds = 0;
    REQUIRE_THROWS_AS(DynamicMesher(bar(2), o), OptionError);
    const StepResult same = mesher.improve();
    REQUIRE(same.transfer.identity);
    REQUIRE_THROWS_AS(transfer_tet_field(same.transfer, std::vector<double>(3)), OptionError);
}


TEST_CASE("DynamicMesher: with a scaling tensor the bounds hold in isotropic space", "[dynamic][aniso]") {
    // A Kuhn cube squeezed to x / 4 in physical space, so that under
    // E = diag(4, 1, 1) (ch. 7) its tets are the good Kuhn tets, while
    // physically they are flat. The mesher must judge (and repair) them in
    // isotropic space.
    MeshData input = test::kuhn_cube(4);
    for (Vec3& p : input.points) p.x() /= 4.0;
    DynamicOptions o;
    o.quality.tensor = TensorField::stretch(0, 4.0);
    o.min_dihedral = 15;
    o.max_dihedral = 160;
    o.check_each_step = true;
    DynamicMesher mesher(input, o);
    auto iso_extreme = [&](const MeshData& m, bool want_min) {
        double best = want_min ? 180.0 : 0.0;
        for (const auto& v : m.tets) {
            const auto a = dihedral_angles(o.quality, m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
            for (double x : a) best = want_min ? std::min(best, x * 180 / M_PI) : std::max(best, x * 180 / M_PI);
        }
        return best;
    };
    REQUIRE(dihedral_extreme(input, true) < 15.0);  // physically outside the bounds ...
    REQUIRE(iso_extreme(input, true) >= 15.0);      // ... but not in isotropic space
    const StepResult still = mesher.step(input.points);
    REQUIRE(still.status == StepStatus::unchanged);
    REQUIRE(still.transfer.identity);

    // Twist about the x axis by up to 12° per step at x_iso = 4 x = 1.
    std::vector<Vec3> rest = mesher.mesh().points;
    long repaired = 0;
    for (int step = 1; step <= 12; ++step) {
        INFO("step " << step);
        std::vector<Vec3> pos(rest.size());
        for (size_t i = 0; i < rest.size(); ++i) {
            const Eigen::AngleAxisd R(4.0 * rest[i].x() * 12.0 * step * M_PI / 180.0, Vec3::UnitX());
            const Vec3 c(rest[i].x(), 0.5, 0.5);
            pos[i] = c + R * (rest[i] - c);
        }
        const StepResult r = mesher.step(pos);
        INFO("status " << static_cast<int>(r.status) << " bad before " << r.stats.bad_tets_before << " after "
                       << r.stats.bad_tets_after);
        REQUIRE(r.stats.inverted_after == 0);
        for (size_t t = 0; t < r.mesh.tets.size(); ++t) REQUIRE(signed_volume(r.mesh, static_cast<int>(t)) > 0.0);
        REQUIRE(r.status != StepStatus::inverted_input);
        if (r.status == StepStatus::bounds_not_met) REQUIRE(r.stats.bad_tets_after < r.stats.bad_tets_before);
        if (r.status == StepStatus::repaired) {
            ++repaired;
            REQUIRE(iso_extreme(r.mesh, true) >= 15.0 - 1e-9);
            REQUIRE(iso_extreme(r.mesh, false) <= 160.0 + 1e-9);
        }
        rest = transfer_vertex_field(r.transfer, rest);
    }
    REQUIRE(repaired >= 2);
}

TEST_CASE("dynamic schedule and step status names", "[dynamic]") {
    for (DynamicSchedule s : {DynamicSchedule::dynamic, DynamicSchedule::static_until_bounds, DynamicSchedule::none})
        CHECK(parse_dynamic_schedule(dynamic_schedule_name(s)) == s);
    CHECK(parse_dynamic_schedule("static") == DynamicSchedule::static_until_bounds);
    CHECK_THROWS_WITH(parse_dynamic_schedule("local"), Catch::Contains("'local'") && Catch::Contains("dynamic, static, none"));
    CHECK(std::string(step_status_name(StepStatus::bounds_not_met)) == "bounds_not_met");
}

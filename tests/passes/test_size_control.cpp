// The size-control phase (§6.3) and size-limited improvement (§6.2) through
// improve_mesh: refinement and coarsening counts, grading, validity after
// every pass, keep_sizes, option errors.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "passes/size_control.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>

#include <cmath>

using namespace remesh;

namespace {

// Pearson correlation of two samples.
double correlation(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double mx = 0, my = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        mx += x[i] / n;
        my += y[i] / n;
    }
    double sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

}  // namespace

TEST_CASE("size control coarsens cube1k to twice its median edge length", "[size]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    const double vol = test::mesh_volume(m);
    const double median = median_edge_length(m);
    ImproveOptions o;
    o.sizes.field = SizeField::constant(2.0 * median);
    o.check_each_pass = true;  // throws if any pass (size passes included) leaves an invalid mesh
    const ImproveResult r = improve_mesh(m, o);
    REQUIRE(r.size.active);
    CHECK(r.size.phase_ran);
    CHECK(r.size.phase_contractions > 0);
    const double ratio = double(r.after.tets) / r.before.tets;
    INFO("tets " << r.before.tets << " -> " << r.after.tets << ", in range " << r.size.after.fraction_in_range);
    // About 1/8 expected for doubled edges; generous bounds for a small mesh.
    CHECK(ratio > 0.06);
    CHECK(ratio < 0.30);
    CHECK(r.size.after.fraction_in_range >= 0.95);
    CHECK(r.size.after.median_length > 1.6 * median);
    CHECK(r.after.inverted == 0);
    CHECK(check_mesh(m).ok());
    CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
    CHECK(r.quality_regressions == 0);
}

TEST_CASE("size control refines cube1k to half its median edge length", "[size]") {
    // The phase alone (Listings 6.1-6.3 + equalization): the static schedule
    // that follows changes the count by a few percent only.
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    const long tets0 = m.num_tets();
    const double vol = test::mesh_volume(m);
    const double median = median_edge_length(m);
    const SizeLimits limits(SizeField::constant(0.5 * median), 0.5, 1.5);
    SizeControlSettings st;
    OpContext base;
    const SizeControlResult res = run_size_control(m, limits, st, base);
    CHECK(res.insertions > 0);
    const double ratio = double(m.num_tets()) / tets0;
    const EdgeLengthSummary e = summarize_edge_lengths(m, limits.field, 0.5, 1.5);
    INFO("tets " << tets0 << " -> " << m.num_tets() << ", in range " << e.fraction_in_range << ", "
                 << res.stop_reason);
    CHECK(ratio >= 6.0);  // about 8 expected for halved edges (reference: 7.32)
    CHECK(ratio <= 9.0);
    CHECK(e.fraction_in_range >= 0.98);
    CHECK(e.median_length < 0.65 * median);
    CHECK(check_mesh(m).ok());
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) REQUIRE(positively_oriented(m, m.tet(t)));
    CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
}

TEST_CASE("a graded field makes edges shorter where the ideal length is smaller", "[size]") {
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    const double median = median_edge_length(m);
    Vec3 lo = m.point(0), hi = lo;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        lo = lo.cwiseMin(m.point(v));
        hi = hi.cwiseMax(m.point(v));
    }
    ImproveOptions o;
    // Long edges on the left, short on the right (Fig. 6.3b).
    o.sizes.field = SizeField::linear_ramp(0, lo.x(), hi.x(), 1.6 * median, 0.5 * median);
    o.check_each_pass = true;
    o.time_limit = 60;
    const ImproveResult r = improve_mesh(m, o);
    std::vector<double> x, len;
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) continue;
        const auto& v = m.tet(t);
        for (const auto& e : kEdgeVertex) {
            if (v[e[0]] > v[e[1]]) continue;  // each edge of a tet pair roughly once; duplicates do not matter
            const Vec3 a = m.point(v[e[0]]), b = m.point(v[e[1]]);
            x.push_back(0.5 * (a.x() + b.x()));
            len.push_back((b - a).norm());
        }
    }
    const double c = correlation(x, len);
    INFO("correlation of edge length with x: " << c << ", in range " << r.size.after.fraction_in_range);
    CHECK(c < -0.6);
    CHECK(r.size.after.fraction_in_range >= 0.9);
    CHECK(check_mesh(m).ok());
    // And the opposite ramp gives the opposite correlation.
    TetMesh m2 = load_mesh(test::data_path("cube1k.node"));
    o.sizes.field = SizeField::linear_ramp(0, lo.x(), hi.x(), 0.5 * median, 1.6 * median);
    improve_mesh(m2, o);
    x.clear();
    len.clear();
    for (TetId t = 0; t < m2.tet_capacity(); ++t) {
        if (!m2.tet_alive(t)) continue;
        const auto& v = m2.tet(t);
        for (const auto& e : kEdgeVertex) {
            const Vec3 a = m2.point(v[e[0]]), b = m2.point(v[e[1]]);
            x.push_back(0.5 * (a.x() + b.x()));
            len.push_back((b - a).norm());
        }
    }
    CHECK(correlation(x, len) > 0.6);
}

TEST_CASE("the size-control phase leaves a valid mesh after every pass", "[size]") {
    TetMesh m = load_mesh(test::data_path("rand1.node"));
    const double median = median_edge_length(m);
    const SizeLimits limits(SizeField::constant(median), 0.5, 1.5);
    SizeControlSettings st;
    long passes = 0;
    st.after_pass = [&](const std::string& name, long) {
        ++passes;
        const CheckReport rep = check_mesh(m);
        INFO("after " << name);
        REQUIRE(rep.ok());
        for (TetId t = 0; t < m.tet_capacity(); ++t)
            if (m.tet_alive(t)) REQUIRE(positively_oriented(m, m.tet(t)));
    };
    OpContext base;
    const SizeControlResult res = run_size_control(m, limits, st, base);
    CHECK(res.ran);
    CHECK(passes >= 3);
    const EdgeLengthSummary e = summarize_edge_lengths(m, limits.field, 0.5, 1.5);
    const EdgeLengthSummary e0 = summarize_edge_lengths(load_mesh(test::data_path("rand1.node")), limits.field, 0.5, 1.5);
    CHECK(e.fraction_in_range > e0.fraction_in_range);
}

TEST_CASE("keep_sizes keeps the median edge length while improving", "[size]") {
    const TetMesh input = load_mesh(test::data_path("rand1.node"));
    const double median = median_edge_length(input);
    TetMesh free_mesh = input, kept = input;
    ImproveOptions o;
    o.time_limit = 60;
    const ImproveResult free_run = improve_mesh(free_mesh, o);
    o.sizes.keep_input = true;
    o.check_each_pass = true;
    const ImproveResult kept_run = improve_mesh(kept, o);
    REQUIRE(kept_run.size.active);
    CHECK_FALSE(kept_run.size.phase_ran);  // limits only
    CHECK(kept_run.size.shortest == 1.0);
    CHECK(kept_run.size.longest == 2.5);
    const double m_free = median_edge_length(free_mesh), m_kept = median_edge_length(kept);
    INFO("median " << median << ": free " << m_free << ", kept " << m_kept << "; tets " << free_run.after.tets
                   << " vs " << kept_run.after.tets);
    // The unconstrained schedule coarsens rand1 a lot; keep_sizes does not.
    CHECK(std::abs(m_kept - median) < std::abs(m_free - median));
    CHECK(kept_run.after.tets > free_run.after.tets);
    CHECK(kept_run.after.min_dihedral_deg > kept_run.before.min_dihedral_deg + 10);
    CHECK(check_mesh(kept).ok());
}

TEST_CASE("keep_sizes' desperation relaxation repairs more and stays within s/F and F*l", "[size]") {
    // rand1: with s = 1 and no relaxation the worst tets cannot be repaired
    // (every repair needs an edge shorter than the median); F = 3 lets the
    // desperation pass create them and keeps the median closer.
    const TetMesh input = load_mesh(test::data_path("rand1.node"));
    const double median = median_edge_length(input);
    TetMesh strict = input, relaxed = input;
    ImproveOptions o;
    o.sizes.keep_input = true;
    o.advanced.size_relaxation = 1.0;
    const ImproveResult strict_run = improve_mesh(strict, o);
    o.advanced.size_relaxation = 0.0;  // default: 3 with keep_sizes
    o.check_each_pass = true;
    const ImproveResult relaxed_run = improve_mesh(relaxed, o);
    INFO("min dihedral strict " << strict_run.after.min_dihedral_deg << ", relaxed " << relaxed_run.after.min_dihedral_deg
                                << "; median " << median << " -> " << median_edge_length(strict) << " / "
                                << median_edge_length(relaxed));
    CHECK(relaxed_run.after.min_dihedral_deg > strict_run.after.min_dihedral_deg);
    CHECK(std::abs(median_edge_length(relaxed) - median) < std::abs(median_edge_length(strict) - median));
    CHECK(check_mesh(relaxed).ok());
}

TEST_CASE("the relaxed limits bound every edge the run creates", "[size]") {
    // cube1k starts within [1/3, 7.5] of its median (rule of size_limits.hpp:
    // the extremes never pass [min(s', min ρ0), max(l', max ρ0)] for the
    // loosest limits s', l' in force); with F = 1 the bound is [1, 2.5] ∪ input.
    const TetMesh input = load_mesh(test::data_path("cube1k.node"));
    const SizeField field = SizeField::constant(median_edge_length(input));
    const EdgeLengthSummary e0 = summarize_edge_lengths(input, field, 1.0, 2.5);
    for (double F : {1.0, 3.0}) {
        TetMesh m = input;
        ImproveOptions o;
        o.sizes.keep_input = true;
        o.advanced.size_relaxation = F;
        const ImproveResult run = improve_mesh(m, o);
        const EdgeLengthSummary e = summarize_edge_lengths(m, field, 1.0, 2.5);
        INFO("F " << F << ": rho " << e0.min_ratio << ".." << e0.max_ratio << " -> " << e.min_ratio << ".." << e.max_ratio);
        CHECK(e.min_ratio >= std::min(1.0 / F, e0.min_ratio) * (1 - 1e-12));
        CHECK(e.max_ratio <= std::max(2.5 * F, e0.max_ratio) * (1 + 1e-12));
        CHECK(run.after.min_dihedral_deg > run.before.min_dihedral_deg);
    }
}

TEST_CASE("impossible size options are rejected", "[size]") {
    TetMesh m = load_mesh(test::data_path("rand1.node"));
    ImproveOptions o;
    o.sizes.keep_input = true;
    o.sizes.field = SizeField::constant(0.1);
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o = ImproveOptions{};
    o.sizes.shortest = 0.5;  // no field
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.sizes.field = SizeField::constant(0.1);
    o.sizes.shortest = 1.5;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.sizes.shortest = 0.5;
    o.sizes.longest = 0.9;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.sizes.longest = 1.5;
    o.advanced.size_relaxation = 0.5;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.advanced.size_relaxation = std::nan("");
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
}

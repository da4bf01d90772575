#include <catch2/catch.hpp>

#include "support/surface_sampling.hpp"
#include "support/test_support.hpp"

#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_generators.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/error.hpp>

#include <algorithm>

#include <cmath>
#include <map>
#include <random>
#include <set>

using namespace remesh;

namespace {

ImproveOptions hausdorff_options(double eps, int rounds) {
    ImproveOptions o;
    o.boundary.mode = BoundaryMode::hausdorff;
    o.boundary.hausdorff = eps;
    o.advanced.max_rounds = rounds;
    o.advanced.resize_escape = false;
    return o;
}

double diagonal(const std::vector<test::Tri>& s) {
    Vec3 lo = s.front()[0], hi = lo;
    for (const auto& t : s)
        for (const Vec3& x : t) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    return (hi - lo).norm();
}

// Feature edges by the classification's rule, as position pairs (sorted).
using Segment = std::array<Vec3, 2>;
std::vector<Segment> feature_edges(const TetMesh& m, double angle_deg, bool all_edges = false) {
    std::map<std::pair<VertexId, VertexId>, std::vector<std::pair<Vec3, int>>> edges;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    const auto v = m.face_vertices(t, f);
                    const Vec3 n = (m.point(v[1]) - m.point(v[0])).cross(m.point(v[2]) - m.point(v[0])).normalized();
                    for (int k = 0; k < 3; ++k)
                        edges[std::minmax(v[k], v[(k + 1) % 3])].push_back({n, m.face_marker(t, f)});
                }
    std::vector<Segment> out;
    const double c = std::cos(angle_deg * M_PI / 180.0);
    for (const auto& [e, faces] : edges)
        if (faces.size() == 2 && (all_edges || faces[0].first.dot(faces[1].first) < c || faces[0].second != faces[1].second))
            out.push_back({m.point(e.first), m.point(e.second)});
    return out;
}

double point_segment_distance(const Vec3& p, const Segment& s) {
    const Vec3 e = s[1] - s[0];
    const double t = std::clamp((p - s[0]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    return (p - (s[0] + t * e)).norm();
}

// Largest distance from samples of the segments `a` to the union of `b`.
double feature_distance(const std::vector<Segment>& a, const std::vector<Segment>& b) {
    double worst = 0;
    for (const Segment& s : a)
        for (int i = 0; i <= 8; ++i) {
            const Vec3 p = s[0] + (i / 8.0) * (s[1] - s[0]);
            double d = 1e300;
            for (const Segment& t : b) d = std::min(d, point_segment_distance(p, t));
            worst = std::max(worst, d);
        }
    return worst;
}

// A box whose surface is bent into a dome on top (curved, with sharp edges),
// boundary markers 1 on the top, 2 elsewhere.
MeshData domed_box(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15);
    MeshData d = kuhn_grid_mesh({n, n, n}, [&](int i, int j, int k) {
        const double x = double(i) / n, y = double(j) / n, z = double(k) / n;
        const bool inner_x = i > 0 && i < n, inner_y = j > 0 && j < n, inner_z = k > 0 && k < n;
        const double jx = inner_x ? jitter(rng) / n : 0, jy = inner_y ? jitter(rng) / n : 0;
        const double jz = inner_z ? jitter(rng) / n : 0;
        const double dome = 0.3 * std::sin(M_PI * x) * std::sin(M_PI * y);
        return Vec3(x + jx, y + jy, (z + jz) * (1.0 + dome));
    });
    TetMesh m = TetMesh::from_data(d);
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    const auto v = m.face_vertices(t, f);
                    const double zmin = std::min({m.point(v[0]).z(), m.point(v[1]).z(), m.point(v[2]).z()});
                    const double x = (m.point(v[0]).x() + m.point(v[1]).x() + m.point(v[2]).x()) / 3;
                    d.faces.push_back({v, zmin > 0.5 && x < 0.5 ? 1 : 2});
                }
    return d;
}

}  // namespace

TEST_CASE("hausdorff mode: the two-sided distance never exceeds the bound (independent dense sampling)",
          "[schedule][hausdorff]") {
    std::mt19937 rng(7);
    struct Case {
        std::string name;
        MeshData data;
    };
    std::vector<Case> cases = {{"ball2k", read_mesh(test::data_path("ball2k.node"))},
                               {"octopus", read_mesh(test::data_path("octopus.node"))},
                               {"domed_box 4", domed_box(4, 11)},
                               {"domed_box 5", domed_box(5, 12)}};
    for (const Case& c : cases) {
        const double eps = std::uniform_real_distribution<double>(2e-4, 5e-3)(rng);
        INFO(c.name << ", eps " << eps);
        TetMesh m = TetMesh::from_data(c.data);
        const std::vector<test::Tri> input = test::surface_triangles(m);
        const double bound = eps * diagonal(input);
        ImproveOptions o = hausdorff_options(eps, 3);
        o.check_each_pass = true;
        const ImproveResult r = improve_mesh(m, o);
        REQUIRE(check_mesh(m).ok());
        CHECK(r.after.inverted == 0);
        REQUIRE(r.surface.active);
        CHECK(r.surface.bound == Approx(bound).epsilon(1e-12));
        const std::vector<test::Tri> output = test::surface_triangles(m);
        const double out_in = test::sampled_one_sided(output, input, 6);
        const double in_out = test::sampled_one_sided(input, output, 6);
        CHECK(out_in <= bound);
        CHECK(in_out <= bound);
        // The library's own measurement agrees with the independent one (both sample).
        CHECK(r.surface.output_to_input <= bound);
        CHECK(r.surface.input_to_output <= bound);
        // The surface really moved (the mode is not the constrained one).
        CHECK(std::max(out_in, in_out) > 0);
    }
}

TEST_CASE("hausdorff mode on a curved domain: octopus at 1e-3 beats the exact boundary's cap and keeps its volume",
          "[schedule][hausdorff]") {
    // The defaults end octopus at 11.36°, its sharpest input feature (two
    // faces meeting at 11.36°); the target at ε = 1e-3 is that angle
    // − 0.5°, with the volume within 0.2 %. The end of the schedule is
    // chaotic on this mesh (docs/performance.md): the renumbering seeds
    // 0-2 end at 10.77°, 12.08° and 12.32°, so the target is asked of the
    // median of the three, and every run must keep the bound and the volume.
    std::vector<double> minima;
    for (unsigned seed : {0u, 1u, 2u}) {
        INFO("seed " << seed);
        TetMesh m = load_mesh(test::data_path("octopus.node"));
        const std::vector<test::Tri> input = test::surface_triangles(m);
        ImproveOptions o;
        o.boundary.mode = BoundaryMode::hausdorff;
        o.boundary.hausdorff = 1e-3;
        o.seed = seed;
        const ImproveResult r = improve_mesh(m, o);
        REQUIRE(check_mesh(m).ok());
        CHECK(r.quality_regressions == 0);
        CHECK(r.after.inverted == 0);
        CHECK(r.after.min_dihedral_deg >= 9.0);
        CHECK(r.after.max_dihedral_deg <= 170.0);
        CHECK(std::abs(r.surface.volume_change()) <= 0.002);
        const double bound = 1e-3 * diagonal(input);
        const std::vector<test::Tri> output = test::surface_triangles(m);
        CHECK(test::sampled_one_sided(output, input, 4) <= bound);
        CHECK(test::sampled_one_sided(input, output, 4) <= bound);
        minima.push_back(r.after.min_dihedral_deg);
    }
    std::sort(minima.begin(), minima.end());
    CHECK(minima[1] >= 10.86);
}

TEST_CASE("hausdorff mode keeps features, corners and marker borders", "[schedule][hausdorff]") {
    const MeshData d = domed_box(5, 3);
    TetMesh m = TetMesh::from_data(d);
    const double angle = 45.0;
    const std::vector<test::Tri> input = test::surface_triangles(m);
    const double eps = 2e-3, bound = eps * diagonal(input);
    const std::vector<Segment> features_in = feature_edges(m, angle);
    REQUIRE(features_in.size() > 20);
    // Corners: vertices on one or three and more feature edges.
    std::map<std::array<double, 3>, int> degree;
    for (const Segment& s : features_in)
        for (const Vec3& x : s) ++degree[{x.x(), x.y(), x.z()}];
    std::set<std::array<double, 3>> corners_in;
    for (const auto& [x, k] : degree)
        if (k != 2) corners_in.insert(x);
    REQUIRE(corners_in.size() >= 8);

    ImproveOptions o = hausdorff_options(eps, 3);
    o.boundary.feature_angle = angle;
    const ImproveResult r = improve_mesh(m, o);
    REQUIRE(check_mesh(m).ok());
    CHECK(r.surface.feature_edges == static_cast<long>(features_in.size()));
    // Every corner is still a vertex, exactly where it was.
    std::set<std::array<double, 3>> points;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v)) points.insert({m.point(v).x(), m.point(v).y(), m.point(v).z()});
    for (const auto& x : corners_in) CHECK(points.count(x) == 1);
    // The feature lines (sharp edges and the marker border) are still there,
    // as chains of boundary edges within the bound of the input's both ways:
    // every point of an input feature line is within the bound of the
    // output's and every point of an output feature edge within the bound of
    // the input's feature lines.
    const std::vector<Segment> features_out = feature_edges(m, angle);
    REQUIRE(!features_out.empty());
    CHECK(feature_distance(features_out, features_in) <= bound);
    CHECK(feature_distance(features_in, features_out) <= bound);
    // The straight ones (the box's edges) are kept exactly: their vertices
    // move only along them. The curved marker border on the dome moved
    // (its vertices slide along it, within the bound).
    auto on_box_edge = [](const Vec3& x) {
        const int k = (x.x() == 0 || x.x() == 1) + (x.y() == 0 || x.y() == 1) + (x.z() == 0 || x.z() == 1);
        return k >= 2;
    };
    std::vector<Segment> straight_in, curved_in;
    for (const Segment& s : features_in)
        (on_box_edge(s[0]) && on_box_edge(s[1]) ? straight_in : curved_in).push_back(s);
    REQUIRE(straight_in.size() >= 40);
    REQUIRE(curved_in.size() >= 4);
    const std::vector<Segment> edges_out = feature_edges(m, angle, true);
    CHECK(feature_distance(straight_in, edges_out) <= 1e-12);
    CHECK(feature_distance(curved_in, edges_out) > 0.1 * bound);
}

TEST_CASE("hausdorff mode with eps 0 reproduces the exact-boundary (constrained) run bit for bit",
          "[schedule][hausdorff]") {
    for (const char* name : {"octopus", "rand1"}) {
        INFO(name);
        TetMesh a = load_mesh(test::data_path(std::string(name) + ".node"));
        TetMesh b = load_mesh(test::data_path(std::string(name) + ".node"));
        ImproveOptions oa;
        oa.advanced.max_rounds = 4;
        ImproveOptions ob = oa;
        ob.boundary.mode = BoundaryMode::hausdorff;
        ob.boundary.hausdorff = 0.0;
        improve_mesh(a, oa);
        const ImproveResult rb = improve_mesh(b, ob);
        CHECK_FALSE(rb.surface.active);
        const MeshData da = a.to_data(), db = b.to_data();
        REQUIRE(da.points.size() == db.points.size());
        REQUIRE(da.tets.size() == db.tets.size());
        CHECK(da.points == db.points);
        CHECK(da.tets == db.tets);
    }
}

TEST_CASE("hausdorff options are validated", "[schedule][hausdorff]") {
    TetMesh m = load_mesh(test::data_path("rand1.node"));
    ImproveOptions o;
    o.boundary.mode = BoundaryMode::hausdorff;
    o.boundary.hausdorff = -1;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    o.boundary.hausdorff = 1e-3;
    o.boundary.feature_angle = 0;
    CHECK_THROWS_AS(improve_mesh(m, o), OptionError);
    CHECK(parse_boundary_mode("hausdorff") == BoundaryMode::hausdorff);
    CHECK(std::string(boundary_mode_name(BoundaryMode::hausdorff)) == "hausdorff");
}

// Size fields (size_field.hpp): analytic fields, per-vertex interpolation,
// file readers and their errors, edge-length summaries.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>

#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

using namespace remesh;

namespace {

std::string temp_path(const std::string& name) {
    return "/tmp/remesh_size_test_" + std::to_string(::getpid()) + "_" + name;
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream f(path);
    f << text;
}

// The IoError message of f(), or "" if it does not throw one.
template <class F>
std::string io_error(F&& f) {
    try {
        f();
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("analytic size fields", "[size]") {
    const SizeField c = SizeField::constant(0.25);
    CHECK(c.is_constant());
    CHECK(c(Vec3(1, 2, 3)) == 0.25);
    CHECK(c.at_edge(Vec3(0, 0, 0), Vec3(5, 5, 5)) == 0.25);

    const SizeField r = SizeField::linear_ramp(0, 0.0, 1.0, 0.2, 0.1);
    CHECK(r(Vec3(0, 7, 7)) == Approx(0.2));
    CHECK(r(Vec3(0.5, 0, 0)) == Approx(0.15));
    CHECK(r(Vec3(1, 0, 0)) == Approx(0.1));
    CHECK(r(Vec3(-3, 0, 0)) == Approx(0.2));  // constant beyond the ends
    CHECK(r(Vec3(4, 0, 0)) == Approx(0.1));
    // Judged at the midpoint: an edge from x = 0 to x = 1 sees 0.15.
    CHECK(r.at_edge(Vec3(0, 0, 0), Vec3(1, 0, 0)) == Approx(0.15));

    const SizeField p = SizeField::near_point(Vec3(0.5, 0.5, 0.5), 0.05, 0.2, 0.5);
    CHECK(p(Vec3(0.5, 0.5, 0.5)) == Approx(0.05));
    CHECK(p(Vec3(0.75, 0.5, 0.5)) == Approx(0.125));
    CHECK(p(Vec3(3, 3, 3)) == Approx(0.2));

    const SizeField f = SizeField::from_function([](const Vec3& x) { return 1.0 + x.x(); });
    CHECK(f(Vec3(2, 0, 0)) == Approx(3.0));
    CHECK_FALSE(f.is_constant());
    CHECK(SizeField().empty());

    CHECK_THROWS_AS(SizeField::constant(0.0), OptionError);
    CHECK_THROWS_AS(SizeField::constant(-1.0), OptionError);
    CHECK_THROWS_AS(SizeField::constant(std::nan("")), OptionError);
    CHECK_THROWS_AS(SizeField::linear_ramp(3, 0, 1, 1, 1), OptionError);
    CHECK_THROWS_AS(SizeField::linear_ramp(0, 1, 1, 1, 1), OptionError);
    CHECK_THROWS_AS(SizeField::linear_ramp(0, 0, 1, 1, -1), OptionError);
    CHECK_THROWS_AS(SizeField::near_point(Vec3::Zero(), 1, 1, 0), OptionError);
    CHECK_THROWS_AS(SizeField::from_function({}), OptionError);
}

TEST_CASE("per-vertex sizes interpolate barycentrically in the mesh", "[size]") {
    const MeshData d = read_mesh(test::data_path("cube1k.node"));
    // A linear function is reproduced exactly by barycentric interpolation.
    auto lin = [](const Vec3& x) { return 1.0 + 0.5 * x.x() - 0.25 * x.y() + 0.125 * x.z(); };
    std::vector<double> v;
    for (const Vec3& p : d.points) v.push_back(lin(p));
    const SizeField f = SizeField::from_vertex_values(d, v);
    Vec3 lo = d.points[0], hi = lo;
    for (const Vec3& p : d.points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int i = 0; i < 500; ++i) {
        const Vec3 x = lo + (hi - lo).cwiseProduct(Vec3(u(rng), u(rng), u(rng))) * 0.98 + 0.01 * (hi - lo);
        CHECK(f(x) == Approx(lin(x)).epsilon(1e-9));
    }
    // At the vertices themselves.
    for (size_t i = 0; i < d.points.size(); i += 17) CHECK(f(d.points[i]) == Approx(v[i]).epsilon(1e-9));
    // Outside the mesh: a clamped value, within the range of the values.
    const double far = f(hi + (hi - lo));
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    CHECK(far >= *mn - 1e-12);
    CHECK(far <= *mx + 1e-12);

    std::vector<double> bad = v;
    bad[3] = -1.0;
    CHECK_THROWS_AS(SizeField::from_vertex_values(d, bad), OptionError);
    bad.pop_back();
    CHECK_THROWS_AS(SizeField::from_vertex_values(d, bad), OptionError);
}

TEST_CASE("size files: text lists and VTU point arrays", "[size]") {
    const MeshData d = read_mesh(test::data_path("rand1.node"));
    const size_t n = d.points.size();
    const std::string txt = temp_path("sizes.txt");
    {
        std::string s = "# one size per vertex\n";
        for (size_t i = 0; i < n; ++i) s += std::to_string(0.1 + 0.001 * i) + (i % 7 ? "\n" : "  # comment\n\n");
        write_text(txt, s);
    }
    const std::vector<double> v = read_vertex_sizes(txt, n);
    REQUIRE(v.size() == n);
    CHECK(v[5] == Approx(0.105));
    const SizeField f = load_size_field(txt, d);
    CHECK(f(d.points[5]) == Approx(0.105));

    // VTU: its own mesh and point array.
    const std::string vtu = temp_path("sizes.vtu");
    std::vector<double> vals(n);
    for (size_t i = 0; i < n; ++i) vals[i] = 0.2 + 0.01 * d.points[i].x();
    write_vtu(vtu, d, {}, {{"size", 1, vals}, {"other", 1, std::vector<double>(n, 1.0)}});
    const SizeField g = load_size_field(vtu, d);
    CHECK(g(d.points[0]) == Approx(vals[0]));
    CHECK(read_vertex_sizes(vtu, n, "other")[3] == 1.0);
    CHECK(io_error([&] { read_vertex_sizes(vtu, n, "nope"); }).find("no point array 'nope'") != std::string::npos);
    CHECK(io_error([&] { read_vertex_sizes(vtu, n + 1); }).find("expected " + std::to_string(n + 1)) !=
          std::string::npos);
    const std::string vtu2 = temp_path("sizes2.vtu");
    write_vtu(vtu2, d, {}, {{"a", 1, vals}, {"b", 1, vals}});
    CHECK(io_error([&] { read_vertex_sizes(vtu2, n); }).find("cannot tell which point array") != std::string::npos);

    // Text errors name the file and the line.
    auto text_error = [&](const std::string& content) {
        write_text(txt, content);
        return io_error([&] { read_vertex_sizes(txt, 3); });
    };
    CHECK(text_error("0.1\n0.2\nabc\n").find(txt + ":3:") == 0);
    CHECK(text_error("0.1\n0.2 0.3\n0.4\n").find(txt + ":2: expected one value per line") == 0);
    CHECK(text_error("0.1\n-0.2\n0.3\n").find(txt + ":2: size -0.2 is not a positive finite length") == 0);
    CHECK(text_error("0.1\n0\n0.3\n").find(txt + ":2:") == 0);
    CHECK(text_error("0.1\n0.2\n").find("found 2 values, expected 3") != std::string::npos);
    CHECK(text_error("0.1\n0.2\n0.3\n# fine\n0.4\n").find(txt + ":5: more values than vertices") == 0);
    CHECK(text_error("0.1\n0.2\n0.3\n").empty());
    CHECK(io_error([&] { read_vertex_sizes(temp_path("missing.txt"), 3); }).find("missing.txt") != std::string::npos);
    std::remove(txt.c_str());
    std::remove(vtu.c_str());
    std::remove(vtu2.c_str());
}

TEST_CASE("edge length summary", "[size]") {
    const TetMesh m = TetMesh::from_data(test::kuhn_cube(3));
    const EdgeLengthSummary s = summarize_edge_lengths(m);
    // Kuhn cells of side 1/3: edges of length h, h√2 and h√3.
    const double h = 1.0 / 3.0;
    CHECK(s.min_length == Approx(h));
    CHECK(s.max_length == Approx(h * std::sqrt(3.0)));
    CHECK(median_edge_length(m) == s.median_length);
    const EdgeLengthSummary r = summarize_edge_lengths(m, SizeField::constant(h), 1.0, 1.5);
    CHECK(r.min_ratio == Approx(1.0));
    CHECK(r.too_short == 0);
    CHECK(r.too_long > 0);  // the cube diagonals, √3 > 1.5
    CHECK(r.fraction_in_range == Approx(1.0 - double(r.too_long) / r.edges));
}

TEST_CASE("size specs (the --size syntax): every form and clear errors", "[size]") {
    const TetMesh m = TetMesh::from_data(test::kuhn_cube(4));  // the unit cube, edges 0.25 to 0.43
    const Vec3 mid(0.5, 0.5, 0.5);
    CHECK(parse_size_field("0.2", m)(mid) == Approx(0.2));
    CHECK(parse_size_field("2x", m)(mid) == Approx(2 * median_edge_length(m)));
    // A ramp over the mesh's extent by default, or between given coordinates.
    const SizeField ramp = parse_size_field("ramp:x:0.1:0.3", m);
    CHECK(ramp(Vec3(0, 0.5, 0.5)) == Approx(0.1));
    CHECK(ramp(Vec3(1, 0.5, 0.5)) == Approx(0.3));
    const SizeField ramp2 = parse_size_field("ramp:z:0.1:0.3:0:2", m);
    CHECK(ramp2(Vec3(0.5, 0.5, 1)) == Approx(0.2));
    const SizeField point = parse_size_field("point:0,0,0:0.05:0.4:1", m);
    CHECK(point(Vec3::Zero()) == Approx(0.05));
    CHECK(point(Vec3(2, 0, 0)) == Approx(0.4));
    for (const char* bad : {"", "abc", "-1", "0x", "ramp:w:0.1:0.2", "ramp:x:0.1", "point:1,2:0.1:0.2:0.3",
                            "point:0,0,0:0.1:0.2", "sphere:1"}) {
        INFO(bad);
        CHECK_THROWS_AS(check_size_spec(bad), OptionError);
        CHECK_THROWS_WITH(parse_size_field(bad, m), Catch::Contains(std::string("size '") + bad + "'"));
    }
}

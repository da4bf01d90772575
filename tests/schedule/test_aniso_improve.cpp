// Anisotropic improvement (reference ch. 7): the schedule, the size limits
// and the size-control phase with a scaling-tensor field; tensor files and
// the --tensor spec parser.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "size/size_limits.hpp"

#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/tensor_field.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>
#include <fstream>

using namespace remesh;

namespace {

/// Bounding box of the alive vertices.
std::pair<Vec3, Vec3> bounds(const TetMesh& m) {
    Vec3 lo = Vec3::Constant(1e300), hi = -lo;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v)) {
            lo = lo.cwiseMin(m.point(v));
            hi = hi.cwiseMax(m.point(v));
        }
    return {lo, hi};
}

/// Every boundary vertex lies on a face of the box [lo, hi].
bool boundary_on_box(const TetMesh& m, const Vec3& lo, const Vec3& hi) {
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f) {
            if (!m.is_boundary_face(t, f)) continue;
            for (VertexId v : m.face_vertices(t, f)) {
                const Vec3& p = m.point(v);
                bool on = false;
                for (int k = 0; k < 3; ++k)
                    on = on || std::abs(p[k] - lo[k]) < 1e-12 || std::abs(p[k] - hi[k]) < 1e-12;
                if (!on) return false;
            }
        }
    }
    return true;
}

/// Mean bounding-box extent of the tets along each axis.
Vec3 mean_extent(const TetMesh& m) {
    Vec3 s = Vec3::Zero();
    long n = 0;
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t)) continue;
        Vec3 lo = m.point(m.tet(t)[0]), hi = lo;
        for (VertexId v : m.tet(t)) {
            lo = lo.cwiseMin(m.point(v));
            hi = hi.cwiseMax(m.point(v));
        }
        s += hi - lo;
        ++n;
    }
    return s / static_cast<double>(std::max(1L, n));
}

}  // namespace

TEST_CASE("improve with a tensor keeps the mesh valid, its volume and its boundary", "[aniso][improve]") {
    // A 4x4x4 Kuhn cube (384 tets) keeps this fast; the CLI test and
    // bench/anisotropy.py run the real meshes.
    const TetMesh input = TetMesh::from_data(test::kuhn_cube(4));
    const auto [lo, hi] = bounds(input);
    const double vol = test::mesh_volume(input);
    struct Case {
        const char* name;
        TensorField field;
        bool sizes;
    };
    const Case cases[] = {
        {"stretch x 3 with size control, 2 stages", TensorField::stretch(0, 3.0), true},
        {"sink, quality only", TensorField::sink(Vec3(0.5, 0.5, 0.5)), false},
    };
    for (const Case& c : cases) {
        INFO(c.name);
        TetMesh m = input;
        ImproveOptions o;
        o.quality.tensor = c.field;
        o.advanced.tensor_size_control = c.sizes;
        o.advanced.tensor_stages = c.sizes ? 2 : 0;
        o.check_each_pass = true;
        o.advanced.max_rounds = 3;
        const ImproveResult r = improve_mesh(m, o);
        CHECK(check_mesh(m).ok());
        CHECK(r.after.inverted == 0);
        CHECK(test::mesh_volume(m) == Approx(vol).epsilon(1e-10));
        const auto [lo1, hi1] = bounds(m);
        CHECK((lo1 - lo).norm() < 1e-12);
        CHECK((hi1 - hi).norm() < 1e-12);
        CHECK(boundary_on_box(m, lo, hi));
        CHECK(r.quality_regressions == 0);
        // Angles are reported in isotropic space and improve there.
        const QualitySummary iso = summarize_quality(m, o.quality);
        CHECK(iso.min_dihedral_deg == Approx(r.after.min_dihedral_deg));
        CHECK(r.size.active == c.sizes);
        CHECK(r.tensor_stages == (c.sizes ? 2 : 1));
        CHECK(r.tensor == c.field.description());
        if (c.sizes) {
            // Size control in isotropic space refines along x only: thinner tets in x.
            CHECK(r.after.tets > 1.2 * r.before.tets);
            const Vec3 e = mean_extent(m), e0 = mean_extent(input);
            CHECK(e.x() / (0.5 * (e.y() + e.z())) < 0.8 * e0.x() / (0.5 * (e0.y() + e0.z())));
            CHECK(r.size.after.fraction_in_range > 0.9);
        } else {
            CHECK(r.after.min_dihedral_deg > r.before.min_dihedral_deg);
        }
    }
}

TEST_CASE("no tensor: improve_mesh gives the isotropic result bit for bit", "[aniso][improve][regression]") {
    TetMesh a = load_mesh(test::data_path("rand1.node"));
    TetMesh b = a;
    ImproveOptions o;
    o.advanced.max_rounds = 3;
    ImproveOptions e = o;
    e.quality.tensor = TensorField{};
    e.advanced.tensor_size_control = true;  // no effect without a tensor
    const ImproveResult ra = improve_mesh(a, o), rb = improve_mesh(b, e);
    CHECK(!rb.size.active);
    CHECK(rb.tensor.empty());
    CHECK(ra.after.min_dihedral_deg == rb.after.min_dihedral_deg);
    CHECK(ra.after.max_dihedral_deg == rb.after.max_dihedral_deg);
    CHECK(ra.after.thresholded_means == rb.after.thresholded_means);
    const MeshData da = a.to_data(), db = b.to_data();
    REQUIRE(da.points.size() == db.points.size());
    CHECK(da.points == db.points);
    CHECK(da.tets == db.tets);
}

TEST_CASE("size limits measure edges in isotropic space", "[aniso][size]") {
    const SizeLimits iso(SizeField::constant(1.0), 0.5, 1.5);
    const SizeLimits aniso(SizeField::constant(1.0), 0.5, 1.5, TensorField::stretch(0, 3.0));
    const Vec3 a(0, 0, 0), bx(0.6, 0, 0), by(0, 0.6, 0);
    CHECK(iso.ratio(a, bx) == Approx(0.6));
    CHECK(aniso.ratio(a, bx) == Approx(1.8));  // too long under E
    CHECK(aniso.ratio(a, by) == Approx(0.6));
    CHECK(!aniso.created_ok(a, bx));
    CHECK(aniso.created_ok(a, by));
    const SizeLimits copy = aniso;  // the tensor is copied with the limits
    CHECK(copy.ratio(a, bx) == Approx(1.8));
    TetMesh m = load_mesh(test::data_path("cube1k.node"));
    const EdgeLengthSummary e0 = summarize_edge_lengths(m);
    const EdgeLengthSummary e3 = summarize_edge_lengths(m, {}, 0.5, 1.5, TensorField::stretch(0, 3.0));
    CHECK(e3.median_length > 1.3 * e0.median_length);
    CHECK(median_edge_length(m, TensorField::stretch(0, 3.0)) == Approx(e3.median_length));
}

TEST_CASE("tensor files: text (6 or 9 components) and errors naming the line", "[aniso][field][io]") {
    MeshData d = test::kuhn_cube(1);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("remesh_tensors_" + std::to_string(::getpid()) + ".txt")).string();
    {
        std::ofstream f(path);
        f << "# XX YY ZZ XY YZ XZ\n";
        for (std::size_t i = 0; i < d.points.size(); ++i) f << (1.0 + d.points[i].x()) << " 1 1 0 0 0\n";
    }
    TensorField f = parse_tensor_field(path, d);
    CHECK(!f.is_constant());
    CHECK(f(Vec3(0.5, 0.5, 0.5))(0, 0) == Approx(1.5));
    CHECK(f(Vec3(0.25, 0.5, 0.5))(0, 0) == Approx(1.25));
    CHECK(f(Vec3(0.25, 0.5, 0.5))(1, 1) == Approx(1.0));
    {
        std::ofstream g(path);
        for (std::size_t i = 0; i < d.points.size(); ++i) g << "2 0 0  0 1 0  0 0 1\n";
    }
    CHECK(parse_tensor_field(path, d)(Vec3(0.5, 0.5, 0.5))(0, 0) == Approx(2.0));
    {
        std::ofstream g(path);
        g << "1 1 1 0 0 0\n1 -1 1 0 0 0\n";
    }
    CHECK_THROWS_WITH(parse_tensor_field(path, d), Catch::Contains(":2:") && Catch::Contains("not positive definite"));
    {
        std::ofstream g(path);
        g << "1 1 1 0 0\n";
    }
    CHECK_THROWS_WITH(parse_tensor_field(path, d), Catch::Contains(":1:") && Catch::Contains("expected 6"));
    {
        std::ofstream g(path);
        g << "1 1 1 0 0 0\n";
    }
    CHECK_THROWS_WITH(parse_tensor_field(path, d), Catch::Contains("expected " + std::to_string(d.points.size())));
    {
        std::ofstream g(path);
        for (std::size_t i = 0; i < d.points.size(); ++i) g << "1 2 0  0 1 0  0 0 1\n";
    }
    CHECK_THROWS_WITH(parse_tensor_field(path, d), Catch::Contains("not symmetric"));
    std::remove(path.c_str());
}

TEST_CASE("tensor specs (the --tensor syntax): built-ins and clear errors", "[aniso][field]") {
    const MeshData d = test::kuhn_cube(1);
    CHECK(parse_tensor_field("stretch:x:3", d)(Vec3::Zero())(0, 0) == 3.0);
    CHECK(parse_tensor_field("stretch:z:0.5", d)(Vec3::Zero())(2, 2) == 0.5);
    CHECK(!parse_tensor_field("sink", d).is_constant());
    CHECK(!parse_tensor_field("swirl:1,2,3", d).is_constant());
    CHECK(!parse_tensor_field("scale-center", d).is_constant());
    CHECK(!parse_tensor_field("sine:normal:2:0.1:0.5", d).is_constant());
    CHECK(parse_tensor_field("matrix:2,1,1,0,0,0", d).is_constant());
    CHECK(parse_tensor_field("matrix:2,0.5,0,0.5,1,0,0,0,1", d)(Vec3::Zero())(0, 1) == 0.5);
    // The default center of scale-center, sink and swirl is the origin.
    CHECK(parse_tensor_field("scale-center", d)(Vec3::Zero())(0, 0) == Approx(2.0));
    CHECK_THROWS_WITH(parse_tensor_field("stretch:w:3", d), Catch::Contains("axis"));
    CHECK_THROWS_WITH(parse_tensor_field("stretch:x:-1", d), Catch::Contains("positive"));
    CHECK_THROWS_WITH(parse_tensor_field("stretch:x", d), Catch::Contains("stretch:AXIS:S"));
    CHECK_THROWS_WITH(parse_tensor_field("stretch:x:abc", d), Catch::Contains("not a number"));
    CHECK_THROWS_WITH(parse_tensor_field("sink:1,2", d), Catch::Contains("X,Y,Z"));
    CHECK_THROWS_WITH(parse_tensor_field("sine:sideways", d), Catch::Contains("along' or 'normal"));
    CHECK_THROWS_WITH(parse_tensor_field("matrix:1,2,3", d), Catch::Contains("6"));
    CHECK_THROWS_WITH(parse_tensor_field("matrix:1,1,1,2,0,0", d), Catch::Contains("not positive definite"));
    CHECK_THROWS_WITH(parse_tensor_field("no/such/file.txt", d), Catch::Contains("neither a built-in"));
    CHECK_THROWS_AS(parse_tensor_field("", d), OptionError);
}

// Tests of the whole-mesh quality summary (reference §2.3, §4.3, Table 4.1).
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/predicates.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <random>

using namespace remesh;

namespace {

/// The number after "key": in a JSON string.
double json_number(const std::string& json, const std::string& key) {
    const std::string needle = "\"" + key + "\": ";
    const auto pos = json.find(needle);
    REQUIRE(pos != std::string::npos);
    return std::strtod(json.c_str() + pos + needle.size(), nullptr);
}

/// The comma-separated entries of the array after "key": [.
std::vector<double> json_array(const std::string& json, const std::string& key) {
    const std::string needle = "\"" + key + "\": [";
    const auto pos = json.find(needle);
    REQUIRE(pos != std::string::npos);
    const auto end = json.find(']', pos);
    std::vector<double> out;
    const char* p = json.c_str() + pos + needle.size();
    const char* stop = json.c_str() + end;
    while (p < stop) {
        char* next = nullptr;
        out.push_back(std::strtod(p, &next));
        p = next;
        while (p < stop && (*p == ',' || *p == ' ')) ++p;
    }
    return out;
}

}  // namespace

TEST_CASE("summarize_quality on a Kuhn cube", "[quality]") {
    const TetMesh mesh = TetMesh::from_data(test::kuhn_cube(3));
    QualityOptions opt;
    const QualitySummary s = summarize_quality(mesh, opt);
    CHECK(s.tets == 162);
    CHECK(s.vertices == 64);
    CHECK(s.inverted == 0);
    CHECK(s.volume == Approx(1.0).margin(1e-12));
    CHECK(s.measure == Measure::biased_min_sine);
    const long total = std::accumulate(s.dihedral_histogram.begin(), s.dihedral_histogram.end(), 0L);
    CHECK(total == 6 * s.tets);

    // A Kuhn (path) simplex (0,0,0),(1,0,0),(1,1,0),(1,1,1) has dihedral angles
    // 45° (twice), 60° (once) and 90° (three times).
    CHECK(s.min_dihedral_deg == Approx(45.0).margin(1e-9));
    CHECK(s.max_dihedral_deg == Approx(90.0).margin(1e-9));
    for (int i = 0; i < 90; ++i) {
        INFO("bin " << i);
        if (i == 22)  // [44,46)
            CHECK(s.dihedral_histogram[i] == 2 * 162);
        else if (i == 30)  // [60,62)
            CHECK(s.dihedral_histogram[i] == 162);
        else if (i == 45)  // [90,92)
            CHECK(s.dihedral_histogram[i] == 3 * 162);
        else
            CHECK(s.dihedral_histogram[i] == 0);
    }

    // Worst qualities, by hand: min sine = sin 45° = √2/2, no obtuse angle so
    // the biased one is the same; edges 1,1,1,√2,√2,√3 (unit cell): ℓrms² = 10/6,
    // V = 1/6, 6√2 V/ℓrms³ = √2 (3/5)^(3/2).
    CHECK(s.worst_min_sine == Approx(std::sqrt(0.5)).epsilon(1e-13));
    CHECK(s.worst_biased_min_sine == Approx(std::sqrt(0.5)).epsilon(1e-13));
    CHECK(s.worst_volume_length == Approx(std::sqrt(2.0) * std::pow(0.6, 1.5)).epsilon(1e-13));
    // r_in = 3V/ΣA with areas ½, ½, √2/2, √2/2: r_in = (½)/(1+√2); R = √3/2.
    const double rr = 3.0 * (0.5 / (1.0 + std::sqrt(2.0))) / (std::sqrt(3.0) / 2.0);
    CHECK(s.worst_radius_ratio == Approx(rr).epsilon(1e-13));
    CHECK(s.worst_sqrt_radius_ratio == Approx(std::sqrt(rr)).epsilon(1e-13));

    // Thresholded means: every tet has quality √2/2, so m(x) = min(x, √2/2).
    const auto thresholds = thresholded_mean_thresholds(opt.measure);
    for (int i = 0; i < 7; ++i) {
        CHECK(s.thresholded_means[i] <= thresholds[i] + 1e-15);
        CHECK(s.thresholded_means[i] == Approx(std::min(thresholds[i], std::sqrt(0.5))).epsilon(1e-13));
        if (i > 0) CHECK(s.thresholded_means[i] >= s.thresholded_means[i - 1]);
    }
}

TEST_CASE("thresholded means are bounded and monotone on a perturbed mesh", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(4));
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-0.03, 0.03);
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v) {
        if (mesh.is_boundary_vertex(v)) continue;
        mesh.move_vertex(v, mesh.point(v) + Vec3(u(rng), u(rng), u(rng)));
    }
    for (Measure m : {Measure::min_sine, Measure::biased_min_sine, Measure::volume_length, Measure::radius_ratio,
                      Measure::sqrt_radius_ratio}) {
        QualityOptions opt;
        opt.measure = m;
        const QualitySummary s = summarize_quality(mesh, opt);
        CHECK(s.measure == m);
        CHECK(s.inverted == 0);
        CHECK(s.volume == Approx(1.0).margin(1e-12));
        const std::vector<double> q = tet_qualities(mesh, opt);
        REQUIRE(q.size() == static_cast<std::size_t>(mesh.tet_capacity()));
        const double worst = *std::min_element(q.begin(), q.end());
        const auto thresholds = thresholded_mean_thresholds(m);
        for (int i = 0; i < 7; ++i) {
            INFO("measure " << measure_name(m) << " threshold " << i);
            CHECK(s.thresholded_means[i] <= thresholds[i] + 1e-15);
            CHECK(s.thresholded_means[i] >= std::min(worst, thresholds[i]) - 1e-15);
            CHECK(s.thresholded_means[i] == Approx(thresholded_mean(q, thresholds[i])).epsilon(1e-13));
            if (i > 0) CHECK(s.thresholded_means[i] >= s.thresholded_means[i - 1]);
        }
        const double worst_in_summary = m == Measure::min_sine          ? s.worst_min_sine
                                        : m == Measure::biased_min_sine ? s.worst_biased_min_sine
                                        : m == Measure::volume_length   ? s.worst_volume_length
                                        : m == Measure::radius_ratio    ? s.worst_radius_ratio
                                                                        : s.worst_sqrt_radius_ratio;
        CHECK(worst_in_summary == worst);

        // Histogram and angle range against the per-tet dihedral angles.
        std::array<long, 90> hist{};
        double lo = 1e300, hi = -1e300;
        for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
            const auto& v = mesh.tet(t);
            for (double angle : dihedral_angles(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]))) {
                const double deg = angle * (180.0 / 3.14159265358979323846);
                lo = std::min(lo, deg);
                hi = std::max(hi, deg);
                ++hist[std::min(89, static_cast<int>(std::floor((deg + 1e-9) / 2.0)))];
            }
        }
        CHECK(s.min_dihedral_deg == Approx(lo).epsilon(1e-14));
        CHECK(s.max_dihedral_deg == Approx(hi).epsilon(1e-14));
        for (int i = 0; i < 90; ++i) {
            INFO("bin " << i);
            CHECK(s.dihedral_histogram[i] == hist[i]);
        }
    }
}

TEST_CASE("thresholded_mean by hand", "[quality]") {
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(thresholded_mean({0.1, 0.5, 0.9, inf}, 0.4) == Approx((0.1 + 0.4 + 0.4) / 3.0));
    CHECK(thresholded_mean({0.1, 0.5, 0.9}, 1.0) == Approx(0.5));
    CHECK(thresholded_mean({-0.2, 0.3}, 0.25) == Approx(0.025));
    CHECK(thresholded_mean({}, 0.3) == 0.0);
    CHECK(thresholded_mean({inf, inf}, 0.3) == 0.0);
}

TEST_CASE("summary counts inverted and degenerate tets exactly", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(2));
    // The centre vertex (1,1,1) of the 2x2x2 grid, moved onto the plane z = 0:
    // tets with three vertices on z = 0 become flat; below it, they invert.
    const VertexId centre = 13;
    REQUIRE(mesh.point(centre).isApprox(Vec3(0.5, 0.5, 0.5)));
    auto count = [&mesh](int sign) {
        long n = 0;
        for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
            const auto& v = mesh.tet(t);
            n += orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])) == sign;
        }
        return n;
    };
    mesh.move_vertex(centre, Vec3(0.4, 0.45, 0.0));
    const long flat = count(0);
    REQUIRE(flat > 0);
    QualitySummary s = summarize_quality(mesh);
    CHECK(s.inverted == flat + count(-1));
    CHECK(s.worst_volume_length == 0.0);
    CHECK(s.worst_min_sine == 0.0);
    CHECK(s.min_dihedral_deg == 0.0);
    CHECK(s.max_dihedral_deg == Approx(180.0).margin(1e-12));
    CHECK(s.dihedral_histogram[0] > 0);
    CHECK(s.dihedral_histogram[89] > 0);
    // Below the plane: those tets invert.
    mesh.move_vertex(centre, Vec3(0.4, 0.45, -0.2));
    const long expected = count(-1) + count(0);
    REQUIRE(count(-1) >= flat);
    s = summarize_quality(mesh);
    CHECK(s.inverted == expected);
    CHECK(s.worst_volume_length < 0.0);
    CHECK(s.worst_min_sine < 0.0);
    CHECK(s.volume == Approx(1.0).margin(1e-12));  // signed volumes still add up
    // Nearly flat: the floating-point filter must defer to the exact predicate.
    mesh.move_vertex(centre, Vec3(0.4, 0.45, 1e-300));
    long expected2 = 0;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        const auto& v = mesh.tet(t);
        expected2 += orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])) <= 0;
    }
    CHECK(summarize_quality(mesh).inverted == expected2);
    CHECK(expected2 < expected);
}

TEST_CASE("summary skips dead tets and vertices without tets", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(2));
    const int tets0 = mesh.num_tets();
    // Split tet 0 at its centroid (1 -> 4), then merge the four back (4 -> 1):
    // three tet slots die and the new vertex is left without tets.
    const TetVertices tv = mesh.tet(0);
    const Vec3 centroid = 0.25 * (mesh.point(tv[0]) + mesh.point(tv[1]) + mesh.point(tv[2]) + mesh.point(tv[3]));
    const VertexId v = mesh.add_vertex(centroid);
    std::vector<TetVertices> split;
    for (int f = 0; f < 4; ++f) {
        TetVertices t = tv;
        t[f] = v;
        split.push_back(t);  // replacing one vertex by an interior point keeps the orientation
    }
    std::vector<TetId> created;
    mesh.replace_tets({0}, split, &created);
    REQUIRE(mesh.num_tets() == tets0 + 3);
    mesh.replace_tets(created, {tv});
    REQUIRE(mesh.num_tets() == tets0);
    REQUIRE(mesh.tet_capacity() == tets0 + 3);
    REQUIRE(mesh.vertex_alive(v));

    const QualitySummary s = summarize_quality(mesh);
    CHECK(s.tets == tets0);
    CHECK(s.vertices == 27);  // the isolated vertex is not counted
    CHECK(s.volume == Approx(1.0).margin(1e-12));
    CHECK(std::accumulate(s.dihedral_histogram.begin(), s.dihedral_histogram.end(), 0L) == 6L * tets0);

    const std::vector<double> q = tet_qualities(mesh, {});
    REQUIRE(q.size() == static_cast<std::size_t>(mesh.tet_capacity()));
    int dead = 0;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) {
            CHECK(q[t] == std::numeric_limits<double>::infinity());
            ++dead;
        } else {
            const auto& w = mesh.tet(t);
            CHECK(q[t] == tet_quality({}, mesh.point(w[0]), mesh.point(w[1]), mesh.point(w[2]), mesh.point(w[3])));
        }
    }
    CHECK(dead == 3);
    CHECK(thresholded_mean(q, thresholded_mean_thresholds(Measure::biased_min_sine)[4]) ==
          Approx(s.thresholded_means[4]).epsilon(1e-14));

    TetMesh empty;
    const QualitySummary e = summarize_quality(empty);
    CHECK(e.tets == 0);
    CHECK(e.vertices == 0);
    CHECK(e.min_dihedral_deg == 0.0);
    CHECK(e.worst_min_sine == 0.0);
    CHECK(summary_to_json(e).find("null") == std::string::npos);
}

TEST_CASE("summary is deterministic across thread counts", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(18));  // 34992 tets: enough chunks to run in parallel
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
        if (!mesh.is_boundary_vertex(v)) mesh.move_vertex(v, mesh.point(v) + Vec3(u(rng), u(rng), u(rng)));
    const std::string reference = summary_to_json(summarize_quality(mesh));
    for (int threads : {1, 2, 3}) {
        // A num_threads clause inside; OpenMP's global setting is left alone.
        CHECK(summary_to_json(summarize_quality(mesh, {}, threads)) == reference);
    }
    CHECK(summary_to_json(summarize_quality(mesh)) == reference);
}

TEST_CASE("summary_to_json and summary_to_text", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(3));
    mesh.move_vertex(21, mesh.point(21) + Vec3(0.013, -0.021, 0.0071));  // interior vertex (1,1,1)/3
    const QualitySummary s = summarize_quality(mesh);
    const std::string json = summary_to_json(s);
    CHECK(json.front() == '{');
    CHECK(json.back() == '}');
    for (const char* key : {"tets", "vertices", "min_dihedral", "max_dihedral", "inverted", "worst_minsine",
                            "worst_biasedminsine", "worst_vlrms3", "worst_radiusratio", "worst_sqrtradiusratio",
                            "volume", "histogram", "thresholded_means", "measure"})
        CHECK(json.find("\"" + std::string(key) + "\":") != std::string::npos);
    CHECK(json.find("\"measure\": \"biasedminsine\"") != std::string::npos);
    // Doubles round-trip exactly.
    CHECK(json_number(json, "tets") == 162);
    CHECK(json_number(json, "vertices") == 64);
    CHECK(json_number(json, "min_dihedral") == s.min_dihedral_deg);
    CHECK(json_number(json, "max_dihedral") == s.max_dihedral_deg);
    CHECK(json_number(json, "worst_minsine") == s.worst_min_sine);
    CHECK(json_number(json, "worst_biasedminsine") == s.worst_biased_min_sine);
    CHECK(json_number(json, "worst_vlrms3") == s.worst_volume_length);
    CHECK(json_number(json, "worst_radiusratio") == s.worst_radius_ratio);
    CHECK(json_number(json, "worst_sqrtradiusratio") == s.worst_sqrt_radius_ratio);
    CHECK(json_number(json, "volume") == s.volume);
    const auto hist = json_array(json, "histogram");
    REQUIRE(hist.size() == 90);
    for (int i = 0; i < 90; ++i) CHECK(hist[i] == s.dihedral_histogram[i]);
    const auto means = json_array(json, "thresholded_means");
    REQUIRE(means.size() == 7);
    for (int i = 0; i < 7; ++i) CHECK(means[i] == s.thresholded_means[i]);
    // Balanced brackets and braces, no NaN/inf tokens.
    CHECK(std::count(json.begin(), json.end(), '{') == 1);
    CHECK(std::count(json.begin(), json.end(), '[') == std::count(json.begin(), json.end(), ']'));
    CHECK(json.find("nan") == std::string::npos);
    CHECK(json.find("inf") == std::string::npos);

    const std::string text = summary_to_text(s);
    CHECK(text.find("tets: 162") != std::string::npos);
    CHECK(text.find("vertices: 64") != std::string::npos);
    CHECK(text.find("inverted: 0") != std::string::npos);
    CHECK(text.find("biasedminsine") != std::string::npos);
    CHECK(text.find("[ 44,  46)") != std::string::npos);
    CHECK(text.find("[ 90,  92)") != std::string::npos);
    CHECK(std::count(text.begin(), text.end(), '\n') >= 6);
}

TEST_CASE("summary_to_json with the options names the tensor", "[quality]") {
    TetMesh mesh = TetMesh::from_data(test::kuhn_cube(2));
    QualityOptions iso;
    const QualitySummary s = summarize_quality(mesh, iso);
    CHECK(summary_to_json(s, iso) == summary_to_json(s));  // no tensor: the plain object
    QualityOptions aniso;
    aniso.tensor = TensorField::stretch(0, 3.0);
    aniso.tensor.set_description("say \"x\\3\"");
    const std::string json = summary_to_json(summarize_quality(mesh, aniso), aniso);
    CHECK(json.back() == '}');
    CHECK(json.find(", \"tensor\": \"say \\\"x\\\\3\\\"\"}") != std::string::npos);
}

TEST_CASE("summarize_quality of a MeshData equals that of its TetMesh", "[quality]") {
    for (const char* name : {"cube1k.node", "rand1.node"}) {
        INFO(name);
        MeshData data = read_mesh(test::data_path(name));
        TetMesh mesh = TetMesh::from_data(data);
        data = mesh.to_data();  // positively oriented, as the MeshData overload requires for equality
        const QualitySummary a = summarize_quality(mesh), b = summarize_quality(data);
        CHECK(a.tets == b.tets);
        CHECK(a.vertices == b.vertices);
        CHECK(a.inverted == b.inverted);
        CHECK(a.min_dihedral_deg == b.min_dihedral_deg);
        CHECK(a.max_dihedral_deg == b.max_dihedral_deg);
        CHECK(a.worst_biased_min_sine == b.worst_biased_min_sine);
        CHECK(a.worst_radius_ratio == b.worst_radius_ratio);
        CHECK(a.volume == b.volume);
        CHECK(a.dihedral_histogram == b.dihedral_histogram);
        CHECK(a.thresholded_means == b.thresholded_means);
    }
    // A tet listed inside out counts as inverted (from_data would reorient it).
    MeshData flipped = TetMesh::from_data(read_mesh(test::data_path("cube1k.node"))).to_data();
    std::swap(flipped.tets[0][0], flipped.tets[0][1]);
    CHECK(summarize_quality(flipped).inverted == 1);
}

#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "support/surface_sampling.hpp"

#include "geometry/surface_distance.hpp"
#include "ops/min_norm_point.hpp"
#include "ops/smoothing.hpp"
#include "ops/surface_bound.hpp"
#include "passes/smoothing_pass.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/predicates.hpp>
#include <remesh/quality.hpp>

#include <algorithm>
#include <limits>
#include <cmath>
#include <random>
#include <sstream>

using namespace remesh;

namespace {

const Measure kAllMeasures[] = {Measure::min_sine, Measure::biased_min_sine, Measure::volume_length,
                                Measure::radius_ratio, Measure::sqrt_radius_ratio};

TetVertices oriented(const std::vector<Vec3>& p, TetVertices t) {
    if (orient3d(p[t[0]], p[t[1]], p[t[2]], p[t[3]]) < 0) std::swap(t[0], t[1]);
    return t;
}

// An octahedron with vertices ±e_i split into 8 tets around the centre vertex 0.
MeshData octahedron_star() {
    MeshData d;
    d.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),
                Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
    for (int x : {1, 2})
        for (int y : {3, 4})
            for (int z : {5, 6}) d.tets.push_back(oriented(d.points, {0, x, y, z}));
    return d;
}

// A regular icosahedron (circumradius ~1.9) split into 20 tets around the centre vertex 0.
MeshData icosahedron_star() {
    MeshData d;
    const double phi = (1 + std::sqrt(5.0)) / 2;
    d.points.push_back(Vec3(0, 0, 0));
    for (double s1 : {-1.0, 1.0})
        for (double s2 : {-phi, phi}) {
            d.points.push_back(Vec3(0, s1, s2));
            d.points.push_back(Vec3(s1, s2, 0));
            d.points.push_back(Vec3(s2, 0, s1));
        }
    const int n = static_cast<int>(d.points.size());
    auto edge = [&](int a, int b) { return std::abs((d.points[a] - d.points[b]).norm() - 2.0) < 1e-9; };
    for (int a = 1; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
            for (int c = b + 1; c < n; ++c)
                if (edge(a, b) && edge(b, c) && edge(a, c)) d.tets.push_back(oriented(d.points, {0, a, b, c}));
    return d;
}

// A fan of `ring.size()` tets (v, r_i, r_{i+1}, apex) with v = vertex 0 on the
// plane z = 0, so that v is a facet vertex.
MeshData facet_fan(const Vec3& v, const std::vector<Vec3>& ring, const Vec3& apex) {
    MeshData d;
    d.points.push_back(v);
    for (const auto& r : ring) d.points.push_back(r);
    d.points.push_back(apex);
    const int k = static_cast<int>(ring.size());
    for (int i = 0; i < k; ++i) d.tets.push_back(oriented(d.points, {0, 1 + i, 1 + (i + 1) % k, k + 1}));
    return d;
}

double star_worst(const TetMesh& m, VertexId v, const QualityOptions& q) {
    std::vector<TetId> star;
    m.vertex_star(v, star);
    double w = INFINITY;
    for (TetId t : star) w = std::min(w, tet_quality(m, t, q));
    return w;
}

bool star_positive(const TetMesh& m, VertexId v) {
    std::vector<TetId> star;
    m.vertex_star(v, star);
    for (TetId t : star)
        if (!positively_oriented(m, m.tet(t))) return false;
    return true;
}

double mesh_volume(const TetMesh& m) {
    double v = 0;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) v += m.volume(t);
    return v;
}

double worst_quality(const TetMesh& m, const QualityOptions& q) {
    double w = INFINITY;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) w = std::min(w, tet_quality(m, t, q));
    return w;
}

bool all_positive(const TetMesh& m) {
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t) && !positively_oriented(m, m.tet(t))) return false;
    return true;
}

// All quality functions of v's star at its current position, as smoothing sees them.
void star_functions(const TetMesh& m, VertexId v, const QualityOptions& q, std::vector<double>& values,
                    std::vector<Vec3>& grads) {
    std::vector<TetId> star;
    m.vertex_star(v, star);
    values.clear();
    grads.clear();
    for (TetId t : star) {
        const auto& tv = m.tet(t);
        const int k = m.local_index(t, v);
        const int* f = kFaceVertex[k];
        double val[6];
        Vec3 g[6];
        const int n = quality_functions(q, m.point(tv[f[0]]), m.point(tv[f[2]]), m.point(tv[f[1]]), m.point(v), val, g);
        for (int i = 0; i < n; ++i) {
            values.push_back(val[i]);
            grads.push_back(g[i]);
        }
    }
}

// Squared distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance2(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
    const double den = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * den) + ac * (vc * den))).squaredNorm();
}

struct Triangle {
    Vec3 a, b, c;
};

std::vector<Triangle> boundary_triangles(const TetMesh& m) {
    std::vector<Triangle> out;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    auto v = m.face_vertices(t, f);
                    out.push_back({m.point(v[0]), m.point(v[1]), m.point(v[2])});
                }
    return out;
}

double distance_to_surface(const Vec3& p, const std::vector<Triangle>& tris) {
    double best = INFINITY;
    for (const auto& t : tris) best = std::min(best, point_triangle_distance2(p, t.a, t.b, t.c));
    return std::sqrt(best);
}

OpContext context(Measure m, OpStatistics* stats = nullptr) {
    OpContext ctx;
    ctx.quality.measure = m;
    ctx.stats = stats;
    return ctx;
}

VertexId first_facet_vertex(const TetMesh& m) {
    for (VertexId w = 0; w < m.vertex_capacity(); ++w)
        if (m.vertex_data(w).kind == VertexKind::facet) return w;
    return kNone;
}

}  // namespace

TEST_CASE("smoothing returns a displaced centre vertex to the optimum of a symmetric star", "[smoothing]") {
    struct Config {
        const char* name;
        MeshData data;
        VertexId centre;
        Vec3 optimum;
    };
    // The octahedron and Kuhn stars have right dihedral angles at the optimum,
    // where the biased minimum sine measure jumps (any displacement makes one
    // of them obtuse and scales its sine by 0.7), so their optimum is an
    // isolated discontinuity: the biased measure is tested on the icosahedron.
    std::vector<Config> configs = {{"icosahedron", icosahedron_star(), 0, Vec3(0, 0, 0)},
                                   {"octahedron", octahedron_star(), 0, Vec3(0, 0, 0)},
                                   {"kuhn_cube(2)", test::kuhn_cube(2), 13, Vec3(0.5, 0.5, 0.5)}};
    for (auto& cfg : configs) {
        REQUIRE(cfg.data.tets.size() == (cfg.name[0] == 'i' ? 20u : cfg.name[0] == 'o' ? 8u : 48u));
        for (Measure measure : kAllMeasures) {
            if (measure == Measure::biased_min_sine && cfg.name[0] != 'i') continue;
            for (const Vec3& offset : {Vec3(0.1, -0.07, 0.05), Vec3(-0.03, 0.12, -0.09), Vec3(0.002, 0.001, -0.003)}) {
                TetMesh m = TetMesh::from_data(cfg.data);
                REQUIRE(m.vertex_data(cfg.centre).kind == VertexKind::interior);
                REQUIRE((m.point(cfg.centre) - cfg.optimum).norm() < 1e-15);
                const double scale = cfg.name[0] == 'k' ? 0.5 : 1.0;  // ~ distance centre-neighbour
                m.move_vertex(cfg.centre, cfg.optimum + scale * offset);
                const OpContext ctx = context(measure);
                const double before = star_worst(m, cfg.centre, ctx.quality);
                SmoothingWorkspace ws;
                const bool moved = smooth_vertex(m, cfg.centre, SmoothingOptions{}, ctx, ws);
                INFO(cfg.name << " " << measure_name(measure) << " offset " << offset.transpose() << " -> "
                              << m.point(cfg.centre).transpose() << " iterations " << ws.iterations);
                CHECK(moved);
                CHECK((m.point(cfg.centre) - cfg.optimum).norm() <= 1e-5 * scale);
                CHECK(star_worst(m, cfg.centre, ctx.quality) > before);
                CHECK(ws.worst_tet_after == Approx(star_worst(m, cfg.centre, ctx.quality)).epsilon(1e-12));
                // At the optimum itself nothing improves any more.
                TetMesh at = TetMesh::from_data(cfg.data);
                CHECK_FALSE(smooth_vertex(at, cfg.centre, SmoothingOptions{}, ctx, ws));
            }
        }
    }
}

TEST_CASE("smoothing stops once the star reaches the sufficient objective", "[smoothing]") {
    // The icosahedron star's centre, displaced: to the optimum without a
    // sufficient objective; with one between the start and the optimum, it
    // stops at or above it in fewer iterations.
    const MeshData star = icosahedron_star();
    const OpContext ctx = context(Measure::biased_min_sine);
    auto smoothed = [&](double sufficient, SmoothingWorkspace& ws) {
        TetMesh m = TetMesh::from_data(star);
        m.move_vertex(0, Vec3(0.1, -0.07, 0.05));
        SmoothingOptions opt;
        opt.sufficient_objective = sufficient;
        REQUIRE(smooth_vertex(m, 0, opt, ctx, ws));
        return star_worst(m, 0, ctx.quality);
    };
    SmoothingWorkspace full, enough;
    const double optimum = smoothed(std::numeric_limits<double>::infinity(), full);
    const double before = full.worst_tet_before;
    const double target = before + 0.5 * (optimum - before);
    const double reached = smoothed(target, enough);
    INFO("before " << before << " target " << target << " reached " << reached << " optimum " << optimum);
    CHECK(reached >= target);
    CHECK(reached < optimum - 1e-6);
    CHECK(enough.iterations < full.iterations);
}

TEST_CASE("smoothing converges to a nonsmooth optimum where several functions tie", "[smoothing]") {
    SECTION("facet vertex, three tets: the three qualities tie") {
        const MeshData d = facet_fan(Vec3(0.3, -0.2, 0), {Vec3(1, 0, 0), Vec3(-0.4, 0.9, 0), Vec3(-0.6, -0.7, 0)},
                                     Vec3(0.15, 0.05, 0.9));
        for (Measure measure : {Measure::volume_length, Measure::sqrt_radius_ratio}) {
            TetMesh m = TetMesh::from_data(d);
            REQUIRE(m.vertex_data(0).kind == VertexKind::facet);
            const OpContext ctx = context(measure);
            SmoothingWorkspace ws;
            REQUIRE(smooth_vertex(m, 0, SmoothingOptions{}, ctx, ws));
            CHECK(m.point(0).z() == 0.0);  // stayed on its plane
            std::vector<double> values;
            std::vector<Vec3> grads;
            star_functions(m, 0, ctx.quality, values, grads);
            REQUIRE(values.size() == 3);
            const double lo = *std::min_element(values.begin(), values.end());
            const double hi = *std::max_element(values.begin(), values.end());
            INFO(measure_name(measure) << " qualities " << values[0] << " " << values[1] << " " << values[2]);
            CHECK(hi - lo <= 1e-6 * lo);
            // No direction in the plane improves all three: the projected
            // gradients' hull (nearly) contains the origin.
            for (auto& g : grads) g.z() = 0;
            const Vec3 dmin = min_norm_point(grads.data(), 3);
            CHECK(dmin.norm() <= 1e-3 * grads[0].norm());
        }
    }
    SECTION("interior vertex of a random star: active functions tie and are stationary") {
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(-0.25, 0.25);
        int ties = 0;
        for (int trial = 0; trial < 20; ++trial) {
            MeshData d = octahedron_star();
            for (size_t i = 1; i < d.points.size(); ++i) d.points[i] += Vec3(u(rng), u(rng), u(rng));
            d.points[0] = Vec3(u(rng), u(rng), u(rng)) * 0.8;
            for (auto& t : d.tets) t = oriented(d.points, t);
            for (Measure measure : {Measure::min_sine, Measure::volume_length}) {
                TetMesh m = TetMesh::from_data(d);
                const OpContext ctx = context(measure);
                SmoothingWorkspace ws;
                smooth_vertex(m, 0, SmoothingOptions{}, ctx, ws);
                std::vector<double> values;
                std::vector<Vec3> grads;
                star_functions(m, 0, ctx.quality, values, grads);
                const double lo = *std::min_element(values.begin(), values.end());
                std::vector<Vec3> active;
                double gmax = 0;
                for (size_t i = 0; i < values.size(); ++i)
                    if (values[i] <= lo * (1 + 1e-4)) {
                        active.push_back(grads[i]);
                        gmax = std::max(gmax, grads[i].norm());
                    }
                INFO("trial " << trial << " " << measure_name(measure) << " active " << active.size());
                CHECK(active.size() >= 2);
                if (active.size() >= 3) ++ties;
                const Vec3 dmin = min_norm_point(active.data(), static_cast<int>(active.size()));
                CHECK(dmin.norm() <= 5e-3 * gmax);
            }
        }
        CHECK(ties >= 30);  // of 40; a generic 3-D nonsmooth optimum ties 4 functions
    }
}

TEST_CASE("smoothing never lowers the worst incident quality nor inverts, on the corpus", "[smoothing]") {
    for (const auto& name : test::small_corpus()) {
        for (BoundaryMode mode : {BoundaryMode::fixed, BoundaryMode::constrained}) {
            TetMesh m = load_mesh(test::data_path(name));
            const double volume0 = mesh_volume(m);
            const double diag = m.bbox_diagonal();
            // Planes / lines of the constrained boundary vertices.
            std::vector<VertexId> constrained;
            std::vector<Vec3> p0, dir;
            for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
                const auto& vd = m.vertex_data(v);
                if (vd.kind == VertexKind::facet || vd.kind == VertexKind::segment) {
                    constrained.push_back(v);
                    p0.push_back(m.point(v));
                    dir.push_back(vd.dir);
                }
            }
            const Measure measure = name == "rand1" ? Measure::volume_length : Measure::biased_min_sine;
            OpStatistics stats;
            const OpContext ctx = context(measure, &stats);
            SmoothingOptions opt;
            opt.boundary = mode;
            SmoothingWorkspace ws;
            double worst = worst_quality(m, ctx.quality);
            long moved = 0, moved_boundary = 0, movable = 0;
            for (VertexId v = 0; v < m.vertex_capacity(); ++v) movable += vertex_movable(m, v, mode);
            for (int pass = 0; pass < 3; ++pass) {
                for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
                    if (!m.vertex_alive(v)) continue;
                    const double before = star_worst(m, v, ctx.quality);
                    const Vec3 pos = m.point(v);
                    const bool did = smooth_vertex(m, v, opt, ctx, ws);
                    const double after = star_worst(m, v, ctx.quality);
                    if (did) {
                        ++moved;
                        if (m.is_boundary_vertex(v)) ++moved_boundary;
                        if (!(after > before)) FAIL(name << " vertex " << v << ": " << before << " -> " << after);
                        if (!star_positive(m, v)) FAIL(name << " vertex " << v << " inverted a tet");
                        if (!(std::abs(ws.worst_tet_before - before) <= 1e-12))
                            FAIL("workspace before " << ws.worst_tet_before << " vs " << before);
                    } else if (!(m.point(v) == pos)) {
                        FAIL(name << " vertex " << v << " moved without success");
                    }
                    if (mode == BoundaryMode::fixed && m.is_boundary_vertex(v) && !(m.point(v) == pos))
                        FAIL(name << " boundary vertex " << v << " moved in fixed mode");
                }
                auto report = check_mesh(m);
                INFO(report.to_string());
                REQUIRE(report.ok());
                REQUIRE(all_positive(m));
                const double w = worst_quality(m, ctx.quality);
                CHECK(w >= worst);
                worst = w;
            }
            INFO(name << " mode " << int(mode));
            CHECK((moved > 0) == (movable > 0));  // knight_delaunay has no interior vertex
            CHECK(stats[OpKind::smoothing].successes == moved);
            CHECK(stats[OpKind::smoothing].attempts >= moved);
            if (mode == BoundaryMode::fixed) CHECK(moved_boundary == 0);
            CHECK(std::abs(mesh_volume(m) - volume0) <= 1e-12 * std::abs(volume0));
            double worst_off = 0;
            for (size_t i = 0; i < constrained.size(); ++i) {
                const Vec3 delta = m.point(constrained[i]) - p0[i];
                const auto kind = m.vertex_data(constrained[i]).kind;
                const double off = kind == VertexKind::facet ? std::abs(delta.dot(dir[i]))
                                                             : (delta - dir[i] * dir[i].dot(delta)).norm();
                worst_off = std::max(worst_off, off);
            }
            CHECK(worst_off <= 1e-12 * diag);
            if (mode == BoundaryMode::constrained && (name == "cube1k" || name == "lshape_delaunay"))
                CHECK(moved_boundary > 0);
        }
    }
}

TEST_CASE("SmoothingPass improves the worst quality of rand1 and cube1k", "[smoothing]") {
    for (const char* name : {"rand1", "cube1k"}) {
        for (Measure measure : {Measure::biased_min_sine, Measure::volume_length}) {
            TetMesh m = load_mesh(test::data_path(name));
            OpStatistics stats;
            const OpContext ctx = context(measure, &stats);
            const QualitySummary s0 = summarize_quality(m, ctx.quality);
            SmoothingPass pass;
            std::vector<TetId> K;
            for (TetId t = 0; t < m.tet_capacity(); ++t)
                if (m.tet_alive(t)) K.push_back(t);
            const SmoothingPassResult r = pass.run(m, K, ctx);
            const QualitySummary s1 = summarize_quality(m, ctx.quality);
            INFO(name << " " << measure_name(measure) << ": min dihedral " << s0.min_dihedral_deg << " -> "
                      << s1.min_dihedral_deg << ", max " << s0.max_dihedral_deg << " -> " << s1.max_dihedral_deg
                      << ", moved " << r.moved << "/" << r.attempted);
            REQUIRE(check_mesh(m).ok());
            CHECK(s1.inverted == 0);
            CHECK(r.moved > 0);
            CHECK(r.tets.size() == K.size());  // K was everything
            CHECK(r.objective_gain > 0);
            CHECK(stats[OpKind::smoothing].successes == r.moved);
            CHECK(stats[OpKind::smoothing].attempts == r.attempted);
            if (measure == Measure::biased_min_sine) CHECK(s1.worst_biased_min_sine > s0.worst_biased_min_sine);
            else CHECK(s1.worst_volume_length > s0.worst_volume_length);
        }
    }
}

TEST_CASE("SmoothingPass returns K' = K plus every tet with a moved vertex", "[smoothing]") {
    TetMesh m = load_mesh(test::data_path("rand1"));
    const OpContext ctx = context(Measure::biased_min_sine);
    // K = the 20 worst tets.
    std::vector<double> q = tet_qualities(m, ctx.quality);
    std::vector<TetId> K;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) K.push_back(t);
    std::sort(K.begin(), K.end(), [&](TetId a, TetId b) { return q[a] < q[b]; });
    K.resize(20);
    std::vector<TetId> Kdup = K;
    Kdup.push_back(K[3]);  // duplicates are dropped
    const TetMesh before = m;
    SmoothingPass pass;
    const SmoothingPassResult r = pass.run(m, Kdup, ctx);
    REQUIRE(r.moved > 0);
    // K first, in the given order.
    REQUIRE(r.tets.size() >= K.size());
    CHECK(std::equal(K.begin(), K.end(), r.tets.begin()));
    // Then exactly the tets outside K with a vertex that moved.
    std::vector<TetId> expected;
    for (TetId t = 0; t < m.tet_capacity(); ++t) {
        if (!m.tet_alive(t) || std::find(K.begin(), K.end(), t) != K.end()) continue;
        bool changed = false;
        for (VertexId v : m.tet(t)) changed |= !(m.point(v) == before.point(v));
        if (changed) expected.push_back(t);
    }
    CHECK(std::vector<TetId>(r.tets.begin() + K.size(), r.tets.end()) == expected);
    // Only vertices of K were smoothed.
    std::vector<VertexId> kv;
    for (TetId t : K)
        for (VertexId v : m.tet(t)) kv.push_back(v);
    long moved = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (!(m.point(v) == before.point(v))) {
            ++moved;
            CHECK(std::find(kv.begin(), kv.end(), v) != kv.end());
        }
    CHECK(moved == r.moved);
    // Deterministic: the same pass on the same input gives the same mesh.
    TetMesh again = before;
    SmoothingPass pass2;
    pass2.run(again, Kdup, ctx);
    CHECK(again.bit_identical(m));
}

TEST_CASE("smoothing is undone bit-identically by rollback and vetoed by accept", "[smoothing]") {
    TetMesh m = load_mesh(test::data_path("cube1k"));
    const TetMesh original = m;
    OpStatistics stats;
    OpContext ctx = context(Measure::biased_min_sine, &stats);
    SECTION("rollback of a whole pass") {
        const Checkpoint cp = m.checkpoint();
        SmoothingPass pass;
        const auto r = pass.run_all(m, ctx);
        REQUIRE(r.moved > 0);
        CHECK_FALSE(m.bit_identical(original));
        m.rollback(cp);
        CHECK(m.bit_identical(original));
    }
    SECTION("accept returning false leaves the mesh untouched") {
        long calls = 0;
        ctx.accept = [&](const TetMesh&, const std::vector<TetId>& created) {
            ++calls;
            return created.empty();
        };
        SmoothingPass pass;
        const auto r = pass.run_all(m, ctx);
        CHECK(r.moved == 0);
        CHECK(calls > 0);
        CHECK(stats[OpKind::smoothing].successes == 0);
        CHECK(m.bit_identical(original));
        CHECK(m.journal_depth() == 0);
    }
    SECTION("OpOutcome lists the incident tets") {
        std::vector<double> q = tet_qualities(m, ctx.quality);
        const TetId worst = static_cast<TetId>(std::min_element(q.begin(), q.end()) - q.begin());
        bool any = false;
        for (VertexId v : m.tet(worst)) {
            const OpOutcome out = smooth_vertex(m, v, SmoothingOptions{}, ctx);
            if (!out.changed) continue;
            any = true;
            std::vector<TetId> star;
            m.vertex_star(v, star);
            std::sort(star.begin(), star.end());
            std::vector<TetId> created = out.created;
            std::sort(created.begin(), created.end());
            CHECK(created == star);
            CHECK(out.removed.empty());
        }
        CHECK(any);
    }
}

TEST_CASE("constrained smoothing keeps corners and fixed vertices, moves facets in their plane", "[smoothing]") {
    TetMesh m = TetMesh::from_data(test::kuhn_cube(3));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.08, 0.08);
    // Perturb facet vertices in their plane and segment vertices on their line.
    std::vector<Vec3> start(m.vertex_capacity());
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const auto& vd = m.vertex_data(v);
        Vec3 delta(u(rng), u(rng), u(rng));
        if (vd.kind == VertexKind::facet) delta -= vd.dir * vd.dir.dot(delta);
        else if (vd.kind == VertexKind::segment) delta = vd.dir * vd.dir.dot(delta);
        else if (vd.kind == VertexKind::corner) delta.setZero();
        m.move_vertex(v, m.point(v) + delta);
        start[v] = m.point(v);
    }
    REQUIRE(all_positive(m));
    m.set_fixed(21, true);  // an interior vertex
    REQUIRE(m.vertex_data(21).kind == VertexKind::interior);
    const OpContext ctx = context(Measure::volume_length);
    const double w0 = worst_quality(m, ctx.quality);
    SmoothingPass pass;
    for (int i = 0; i < 4; ++i) pass.run_all(m, ctx);
    CHECK(worst_quality(m, ctx.quality) > w0);
    long moved_facet = 0, moved_segment = 0;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
        const auto& vd = m.vertex_data(v);
        const Vec3 delta = m.point(v) - start[v];
        if (vd.kind == VertexKind::corner || vd.fixed) CHECK(delta.squaredNorm() == 0.0);
        if (vd.kind == VertexKind::facet) {
            CHECK(std::abs(delta.dot(vd.dir)) <= 1e-15);
            moved_facet += delta.squaredNorm() > 0;
        }
        if (vd.kind == VertexKind::segment) {
            CHECK((delta - vd.dir * vd.dir.dot(delta)).norm() <= 1e-15);
            moved_segment += delta.squaredNorm() > 0;
        }
    }
    CHECK(moved_facet > 10);
    CHECK(moved_segment > 5);
    CHECK(mesh_volume(m) == Approx(1.0).epsilon(1e-13));
}

TEST_CASE("quadric smoothing: surface error grows with alpha and shrinks with beta", "[smoothing]") {
    for (const char* name : {"knight_delaunay", "octopus"}) {
        const TetMesh original = load_mesh(test::data_path(name));
        const std::vector<Triangle> surface = boundary_triangles(original);
        const double diag = original.bbox_diagonal();
        struct Run {
            double alpha, beta, mean_moved, mean_all, worst;
            long moved;
        };
        auto run = [&](double alpha, double beta) {
            TetMesh m = original;
            const OpContext ctx = context(Measure::biased_min_sine);
            SmoothingOptions opt;
            opt.boundary = BoundaryMode::quadric;
            opt.quadric_offset = alpha;
            opt.quadric_scale = beta;
            SmoothingPass pass(opt);
            for (int i = 0; i < 3; ++i) pass.run_all(m, ctx);
            REQUIRE(check_mesh(m).ok());
            REQUIRE(all_positive(m));
            double sum = 0;
            long moved = 0, boundary = 0;
            for (VertexId v = 0; v < m.vertex_capacity(); ++v) {
                if (!m.is_boundary_vertex(v)) continue;
                ++boundary;
                if (m.point(v) == original.point(v)) continue;
                ++moved;
                sum += distance_to_surface(m.point(v), surface);
            }
            return Run{alpha, beta, moved ? sum / moved / diag : 0.0, sum / boundary / diag,
                       worst_quality(m, ctx.quality), moved};
        };
        const Run base = run(0.8, 500), lo_alpha = run(0.6, 500), hi_alpha = run(1.0, 500);
        const Run lo_beta = run(0.8, 50), hi_beta = run(0.8, 5000);
        std::ostringstream table;
        for (const Run& r : {lo_alpha, base, hi_alpha, lo_beta, hi_beta})
            table << name << " alpha " << r.alpha << " beta " << r.beta << ": moved " << r.moved
                  << ", mean distance of moved / bbox " << r.mean_moved << ", over all boundary " << r.mean_all
                  << ", worst " << r.worst << "\n";
        INFO(table.str());
        CHECK(lo_alpha.mean_all < base.mean_all);
        CHECK(base.mean_all < hi_alpha.mean_all);
        CHECK(lo_beta.mean_all > base.mean_all);
        CHECK(base.mean_all > hi_beta.mean_all);
        CHECK(lo_alpha.mean_moved < hi_alpha.mean_moved);
        CHECK(lo_beta.mean_moved > hi_beta.mean_moved);
        CHECK(base.moved > 0);
        // α = 0 is below every tet quality: the vertex quality is always the
        // worst function and is already optimal at home, so nothing moves.
        CHECK(run(0.0, 500).moved == 0);
        // Scale invariance of the normalized quadric: the same mesh scaled by
        // 1024 (exact in floating point) smooths to the same relative shape.
        {
            MeshData scaled = original.to_data();
            for (auto& p : scaled.points) p *= 1024.0;
            TetMesh big = TetMesh::from_data(scaled);
            TetMesh small = original;
            const OpContext ctx = context(Measure::biased_min_sine);
            SmoothingOptions opt;
            opt.boundary = BoundaryMode::quadric;
            SmoothingPass p1(opt), p2(opt);
            p1.run_all(small, ctx);
            p2.run_all(big, ctx);
            double worst_diff = 0;
            for (VertexId v = 0; v < small.vertex_capacity(); ++v)
                worst_diff = std::max(worst_diff, (big.point(v) / 1024.0 - small.point(v)).norm());
            CHECK(worst_diff <= 1e-12 * diag);
        }
        // Moving the boundary buys quality (Table 3.1, bottom).
        TetMesh fixed = original;
        SmoothingOptions fopt;
        fopt.boundary = BoundaryMode::fixed;
        SmoothingPass fpass(fopt);
        const OpContext ctx = context(Measure::biased_min_sine);
        for (int i = 0; i < 3; ++i) fpass.run_all(fixed, ctx);
        CHECK(hi_alpha.worst >= worst_quality(fixed, ctx.quality));
    }
}

TEST_CASE("quadric smoothing pulls a displaced boundary vertex back towards home", "[smoothing]") {
    // A boundary vertex of a good mesh displaced off its surface: its vertex
    // quality α − βQ̂ is the worst function, so smoothing moves it back.
    TetMesh m = TetMesh::from_data(test::kuhn_cube(3));
    const VertexId v = first_facet_vertex(m);
    REQUIRE(v != kNone);
    const Vec3 home = m.vertex_data(v).home;
    const Vec3 normal = m.vertex_data(v).dir;
    m.move_vertex(v, home - 0.03 * normal);  // inwards by 3% of the edge length 1/3 ... roughly
    SmoothingOptions opt;
    opt.boundary = BoundaryMode::quadric;
    const double q0 = quadric_vertex_quality(m, v, m.point(v), opt);
    CHECK(q0 < 0.8);
    const OpContext ctx = context(Measure::biased_min_sine);
    SmoothingWorkspace ws;
    REQUIRE(smooth_vertex(m, v, opt, ctx, ws));
    const double dist0 = 0.03, dist1 = std::abs((m.point(v) - home).dot(normal));
    CHECK(dist1 < 0.5 * dist0);
    CHECK(ws.objective_after > ws.objective_before);
    CHECK(quadric_vertex_quality(m, v, m.point(v), opt) > q0);
    // At home the vertex quality is α; it is scale invariant.
    SmoothingOptions o2 = opt;
    o2.quadric_offset = 0.7;
    CHECK(quadric_vertex_quality(m, v, home, o2) == Approx(0.7).margin(1e-12));
    // Interior vertices have no quadric term.
    CHECK(std::isinf(quadric_vertex_quality(m, 21, m.point(21), opt)));
}

TEST_CASE("hausdorff smoothing backs off to the bound instead of giving the move up", "[smoothing][hausdorff]") {
    // A dent: a facet vertex pushed inwards by 0.03, and the dented surface
    // taken as the reference. The tets want the vertex back in the plane,
    // 0.03 away, but the bound is 0.01: the move must stop within it.
    TetMesh m = TetMesh::from_data(test::kuhn_cube(3));
    const VertexId v = first_facet_vertex(m);
    REQUIRE(v != kNone);
    const Vec3 home = m.vertex_data(v).home;
    const Vec3 normal = m.vertex_data(v).dir.normalized();
    const Vec3 dented = home - 0.03 * normal;
    m.move_vertex(v, dented);
    const std::vector<test::Tri> reference_triangles = test::surface_triangles(m);
    const SurfaceDistance reference({reference_triangles.begin(), reference_triangles.end()});
    SurfaceBound bound;
    bound.reference = &reference;
    bound.eps = 0.01;
    OpContext ctx = context(Measure::biased_min_sine);
    SmoothingOptions opt;
    opt.boundary = BoundaryMode::hausdorff;
    SmoothingWorkspace ws;
    SECTION("without the bound it goes back to the plane") {
        REQUIRE(smooth_vertex(m, v, opt, ctx, ws));
        CHECK(std::abs((m.point(v) - dented).dot(normal)) > 0.02);
    }
    SECTION("with it, it moves as far as the bound lets it") {
        ctx.surface_bound = &bound;
        REQUIRE(smooth_vertex(m, v, opt, ctx, ws));
        CHECK(ws.worst_tet_after > ws.worst_tet_before);
        CHECK(reference.distance(m.point(v)) <= bound.eps);
        CHECK((m.point(v) - dented).norm() > 0.002);
        const std::vector<test::Tri> now = test::surface_triangles(m);
        CHECK(test::sampled_one_sided(now, reference_triangles, 8) <= bound.eps);
        CHECK(test::sampled_one_sided(reference_triangles, now, 8) <= bound.eps);
        CHECK(check_mesh(m).ok());
    }
}

TEST_CASE("hausdorff smoothing keeps the domain's volume where it moves in the volume plane", "[smoothing][hausdorff]") {
    // A curved domain classified by features: most boundary vertices are
    // free. One smoothing pass over the whole mesh, within the bound.
    auto run = [](double free_below, double& volume_change, long& moved) {
        TetMesh m = load_mesh(test::data_path("ball2k"));
        ClassificationOptions co;
        co.feature_angle = 45.0;
        classify_boundary(m, co);
        const std::vector<test::Tri> input = test::surface_triangles(m);
        const SurfaceDistance reference({input.begin(), input.end()});
        SurfaceBound bound;
        bound.reference = &reference;
        bound.eps = 1e-3 * reference.bounding_box_diagonal();
        bound.free_below = free_below;
        OpContext ctx = context(Measure::biased_min_sine);
        ctx.surface_bound = &bound;
        SmoothingOptions opt;
        opt.boundary = BoundaryMode::hausdorff;
        const double v0 = mesh_volume(m);
        moved = 0;
        SmoothingWorkspace ws;
        for (VertexId v = 0; v < m.vertex_capacity(); ++v)
            if (m.vertex_alive(v) && m.vertex_data(v).kind == VertexKind::facet && smooth_vertex(m, v, opt, ctx, ws)) ++moved;
        volume_change = mesh_volume(m) / v0 - 1.0;
        REQUIRE(check_mesh(m).ok());
        const std::vector<test::Tri> now = test::surface_triangles(m);
        CHECK(test::sampled_one_sided(now, input, 4) <= bound.eps);
    };
    double in_plane = 0, free = 0;
    long moved_in_plane = 0, moved_free = 0;
    run(-INFINITY, in_plane, moved_in_plane);  // every free vertex in its volume plane
    run(INFINITY, free, moved_free);           // every one free
    CHECK(moved_in_plane > 50);
    CHECK(std::abs(in_plane) < 1e-12);
    // Free, the tets pull the surface one way: the volume changes.
    CHECK(moved_free > 50);
    CHECK(std::abs(free) > 1e-5);
}

TEST_CASE("Laplacian smoothing (comparison option) never worsens or inverts", "[smoothing]") {
    TetMesh m = load_mesh(test::data_path("rand1"));
    const OpContext ctx = context(Measure::biased_min_sine);
    SmoothingOptions opt;
    opt.laplacian = true;
    const double w0 = worst_quality(m, ctx.quality);
    const double volume0 = mesh_volume(m);
    SmoothingPass pass(opt);
    long moved = 0;
    for (int i = 0; i < 3; ++i) moved += pass.run_all(m, ctx).moved;
    CHECK(moved > 0);
    CHECK(all_positive(m));
    CHECK(worst_quality(m, ctx.quality) >= w0);
    CHECK(std::abs(mesh_volume(m) - volume0) <= 1e-12 * volume0);
    // Optimization-based smoothing does at least as well on the worst tet.
    TetMesh o = load_mesh(test::data_path("rand1"));
    SmoothingPass opass;
    for (int i = 0; i < 3; ++i) opass.run_all(o, ctx);
    CHECK(worst_quality(o, ctx.quality) >= worst_quality(m, ctx.quality));
}

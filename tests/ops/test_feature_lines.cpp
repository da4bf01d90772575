#include <catch2/catch.hpp>

#include "support/surface_sampling.hpp"
#include "support/test_support.hpp"

#include "core/feature_edges.hpp"
#include "geometry/curve_distance.hpp"
#include "geometry/surface_distance.hpp"
#include "ops/edge_contraction.hpp"
#include "ops/smoothing.hpp"
#include "ops/surface_bound.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace remesh;

namespace {

using Edge = std::pair<VertexId, VertexId>;

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 e = b - a;
    const double t = e.squaredNorm() > 0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (a + t * e)).norm();
}

// Largest distance from samples of the segments `from` to the union of `to`
// (own closest-point code, 64 samples per segment).
double sampled(const std::vector<Segment3>& from, const std::vector<Segment3>& to) {
    double worst = 0;
    for (const Segment3& s : from)
        for (int i = 0; i <= 64; ++i) {
            const Vec3 p = s[0] + (i / 64.0) * (s[1] - s[0]);
            double d = INFINITY;
            for (const Segment3& q : to) d = std::min(d, point_segment_distance(p, q[0], q[1]));
            worst = std::max(worst, d);
        }
    return worst;
}

std::vector<Segment3> positions(const TetMesh& m, const std::set<Edge>& edges) {
    std::vector<Segment3> out;
    for (const auto& [a, b] : edges) out.push_back({m.point(a), m.point(b)});
    return out;
}

}  // namespace

TEST_CASE("vertices of bent feature lines slide and contract within the bound of the input's lines",
          "[smoothing][contraction][hausdorff]") {
    // bunny_q: a decimated surface, whose folds of over 45° make many short
    // curved feature lines.
    TetMesh m = load_mesh(test::data_path("bunny_q"));
    ClassificationOptions co;
    co.feature_angle = 45.0;
    classify_boundary(m, co);
    std::set<Edge> lines;  // the mesh's feature edges, followed through the operations by handle
    for (const auto& e : feature_edges(m, co)) lines.insert({e[0], e[1]});
    const std::vector<Segment3> input_lines = positions(m, lines);
    const std::vector<test::Tri> input = test::surface_triangles(m);
    const SurfaceDistance reference({input.begin(), input.end()});
    const CurveDistance reference_lines(input_lines);
    SurfaceBound bound;
    bound.reference = &reference;
    bound.features = &reference_lines;
    bound.eps = 1e-3 * reference.bounding_box_diagonal();
    OpContext ctx;
    ctx.surface_bound = &bound;
    std::vector<VertexId> bent;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v) && m.vertex_data(v).kind == VertexKind::segment && !(m.vertex_data(v).dir.norm() > 0.5))
            bent.push_back(v);
    REQUIRE(bent.size() > 60);

    SmoothingOptions opt;
    opt.boundary = BoundaryMode::hausdorff;
    SmoothingWorkspace ws;
    long moved = 0;
    for (int sweep = 0; sweep < 3; ++sweep)
        for (VertexId v : bent) moved += m.vertex_alive(v) && smooth_vertex(m, v, opt, ctx, ws);
    CHECK(moved > 10);
    REQUIRE(check_mesh(m).ok());
    // The lines moved, within the bound both ways.
    CHECK(sampled(input_lines, positions(m, lines)) > 0.2 * bound.eps);
    CHECK(sampled(positions(m, lines), input_lines) <= bound.eps);
    CHECK(sampled(input_lines, positions(m, lines)) <= bound.eps);

    // Contraction of a bent-line vertex into one of its feature neighbours:
    // (a, r), (r, s) become (a, s). A larger bound (the invariant holds for
    // it too), since the chord (a, s) mostly cuts the bend by more than 1e-3.
    bound.eps *= 10;
    ContractionOptions copt;
    copt.smoothing = opt;
    OpContext lenient = ctx;
    lenient.require_improvement = false;
    long contracted = 0;
    for (VertexId r : bent) {
        if (!m.vertex_alive(r)) continue;
        std::vector<VertexId> ends;
        for (const auto& [a, b] : lines)
            if (a == r || b == r) ends.push_back(a == r ? b : a);
        REQUIRE(ends.size() == 2);
        for (VertexId s : ends) {
            if (!contract_edge_onto(m, s, r, copt, lenient).changed) continue;
            ++contracted;
            const VertexId other = s == ends[0] ? ends[1] : ends[0];
            lines.erase(std::minmax(r, s));
            lines.erase(std::minmax(r, other));
            lines.insert(std::minmax(other, s));
            break;
        }
    }
    CHECK(contracted > 20);
    REQUIRE(check_mesh(m).ok());
    CHECK(sampled(positions(m, lines), input_lines) <= bound.eps);
    CHECK(sampled(input_lines, positions(m, lines)) <= bound.eps);
}

// Set-up and report of the hausdorff boundary mode (surface_reference.hpp).
#include "passes/surface_reference.hpp"

#include "core/feature_edges.hpp"

#include <algorithm>

namespace remesh {

std::vector<Triangle3> boundary_triangles(const TetMesh& mesh) {
    std::vector<Triangle3> out;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
        if (!mesh.tet_alive(t)) continue;
        for (int f = 0; f < 4; ++f)
            if (mesh.is_boundary_face(t, f)) {
                const auto v = mesh.face_vertices(t, f);
                out.push_back({mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2])});
            }
    }
    return out;
}

double domain_volume(const TetMesh& mesh) {
    double v = 0;
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t)) v += mesh.volume(t);
    return v;
}

double sampled_distance(const std::vector<Triangle3>& surface, const SurfaceDistance& to) {
    // Barycentric grid of level 4: the corners, three points on each edge
    // (its midpoint among them) and three inside.
    constexpr int n = 4;
    double worst = 0;
    for (const Triangle3& t : surface)
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const Vec3 p = (static_cast<double>(i) * t[0] + static_cast<double>(j) * t[1] +
                                static_cast<double>(n - i - j) * t[2]) / n;
                worst = std::max(worst, to.distance(p));
            }
    return worst;
}

namespace {

ClassificationOptions feature_classification(const BoundaryOptions& options, int threads) {
    ClassificationOptions c;
    c.feature_angle = options.feature_angle;
    c.threads = threads;
    return c;
}

std::vector<Segment3> feature_lines(const TetMesh& mesh, const ClassificationOptions& classification) {
    std::vector<Segment3> out;
    for (const auto& e : feature_edges(mesh, classification)) out.push_back({mesh.point(e[0]), mesh.point(e[1])});
    return out;
}

}  // namespace

SurfaceReference::SurfaceReference(TetMesh& mesh, const BoundaryOptions& options, int threads)
    : m_reference(boundary_triangles(mesh)),
      m_features(feature_lines(mesh, feature_classification(options, threads))) {
    const BoundaryClassification c = classify_boundary(mesh, feature_classification(options, threads));
    m_start.active = true;
    m_start.diagonal = m_reference.bounding_box_diagonal();
    m_start.bound = options.hausdorff_absolute ? options.hausdorff : options.hausdorff * m_start.diagonal;
    m_start.volume_before = domain_volume(mesh);
    m_start.feature_edges = c.feature_edges;
    m_start.segment_vertices = c.segment_vertices;
    m_start.corner_vertices = c.corner_vertices;
    m_bound.reference = &m_reference;
    m_bound.features = &m_features;
    m_bound.eps = m_start.bound;
}

SurfaceReport SurfaceReference::report(const TetMesh& mesh) const {
    SurfaceReport r = m_start;
    const std::vector<Triangle3> now = boundary_triangles(mesh);
    const SurfaceDistance output(now);
    std::vector<Triangle3> input;
    input.reserve(static_cast<size_t>(m_reference.size()));
    for (int i = 0; i < m_reference.size(); ++i) input.push_back(m_reference.triangle(i));
    r.output_to_input = sampled_distance(now, m_reference);
    r.input_to_output = sampled_distance(input, output);
    r.volume_after = domain_volume(mesh);
    return r;
}

}  // namespace remesh

#include "ops/operation.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace remesh {

const char* op_kind_name(OpKind k) {
    switch (k) {
        case OpKind::edge_removal: return "edge_removal";
        case OpKind::boundary_edge_removal: return "boundary_edge_removal";
        case OpKind::face_removal: return "face_removal";
        case OpKind::multi_face_removal: return "multi_face_removal";
        case OpKind::flip_22: return "flip_22";
        case OpKind::smoothing: return "smoothing";
        case OpKind::contraction: return "contraction";
        case OpKind::insertion: return "insertion";
        default: return "unknown";
    }
}

OpStatistics& OpStatistics::operator+=(const OpStatistics& o) {
    for (size_t i = 0; i < ops.size(); ++i) {
        ops[i].attempts += o.ops[i].attempts;
        ops[i].successes += o.ops[i].successes;
        ops[i].seconds += o.ops[i].seconds;
    }
    ring_limit_hits += o.ring_limit_hits;
    return *this;
}

double tet_quality(const TetMesh& mesh, const TetVertices& v, const QualityOptions& q) {
    return tet_quality(q, mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
}

double tet_quality(const TetMesh& mesh, TetId t, const QualityOptions& q) { return tet_quality(mesh, mesh.tet(t), q); }

double worst_quality(const TetMesh& mesh, const std::vector<TetId>& tets, const QualityOptions& q) {
    double w = std::numeric_limits<double>::infinity();
    for (TetId t : tets)
        if (mesh.tet_alive(t)) w = std::min(w, tet_quality(mesh, t, q));
    return w;
}

bool try_replace_tets(TetMesh& mesh, const std::vector<TetId>& old_tets, const std::vector<TetVertices>& new_tets,
                      std::vector<TetId>& created, const OpContext& ctx) {
    try {
        mesh.replace_tets(old_tets, new_tets, &created);
        return true;
    } catch (const std::logic_error& e) {  // replace_tets validates before it changes anything
        if (ctx.logger) ctx.logger->debug(std::string("operation refused: ") + e.what());
        created.clear();
        return false;
    }
}

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

QualityOptions volume_length_options(const OpContext& ctx) {
    QualityOptions q = ctx.quality;
    q.measure = Measure::volume_length;
    return q;
}

}  // namespace

double spire_reference(const TetMesh& mesh, const std::vector<TetId>& before, const OpContext& ctx) {
    if (!(ctx.min_volume_length > 0.0)) return kNegInf;
    return std::min(ctx.min_volume_length, worst_quality(mesh, before, volume_length_options(ctx)));
}

bool spire_guard_holds(const TetMesh& mesh, const std::vector<TetId>& after, double reference, const OpContext& ctx) {
    if (reference == kNegInf) return true;
    return worst_quality(mesh, after, volume_length_options(ctx)) >= reference;
}

bool positively_oriented(const TetMesh& mesh, const TetVertices& v) {
    return orient3d(mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3])) > 0;
}

}  // namespace remesh

#include "passes/pass_settings.hpp"

#include <remesh/error.hpp>

#include <cmath>
#include <string>

namespace remesh {

PassSettings pass_settings(const BoundaryOptions& boundary, const OperationOptions& operations) {
    PassSettings p;
    p.operations = operations;
    p.smooth.boundary = boundary.mode;
    p.insert.classification.feature_angle = boundary.mode == BoundaryMode::hausdorff ? boundary.feature_angle : 0.0;
    p.smooth.quadric_offset = boundary.quadric_offset;
    p.smooth.quadric_scale = boundary.quadric_scale;
    p.topo.edge_removal = operations.edge_removal;
    p.topo.boundary_edge_removal = operations.boundary_edge_removal;
    p.topo.face_removal = operations.face_removal;
    p.topo.multi_face_removal = operations.multi_face_removal;
    p.topo.flip_22 = operations.flip_22;
    p.contract.smoothing = p.smooth;
    p.contract.smooth_merged_vertex = operations.smoothing;
    p.insert.smoothing = p.smooth;
    p.insert.topological = p.topo;
    p.insert.boundary_insertion = operations.boundary_insertion;
    p.insert.smooth_cavity = operations.smoothing;
    return p;
}

OpContext operation_context(const QualityOptions& quality, const BoundaryOptions& boundary, int threads) {
    OpContext ctx;
    ctx.quality = quality;
    ctx.threads = threads;
    // Folded boundary flips move the surface: only where the mode lets it move.
    if (boundary.mode == BoundaryMode::quadric) ctx.boundary_fold_angle = boundary.flip_angle * M_PI / 180.0;
    // Hausdorff mode: any edge that is no feature may flip (the surface bound
    // decides; boundary_ring_flippable keeps features).
    if (boundary.mode == BoundaryMode::hausdorff) ctx.boundary_fold_angle = boundary.feature_angle * M_PI / 180.0;
    return ctx;
}

void validate_quality_options(const QualityOptions& q) {
    if (!(q.obtuse_bias > 0 && q.obtuse_bias <= 1))
        throw OptionError("quality.obtuse_bias must be in (0, 1], got " + std::to_string(q.obtuse_bias));
}

void validate_boundary_options(const BoundaryOptions& b) {
    if (!(b.quadric_scale >= 0) || !std::isfinite(b.quadric_scale))
        throw OptionError("boundary.quadric_scale must be a finite number >= 0, got " + std::to_string(b.quadric_scale));
    if (!std::isfinite(b.quadric_offset))
        throw OptionError("boundary.quadric_offset must be finite, got " + std::to_string(b.quadric_offset));
    if (!(b.flip_angle >= 0.0 && b.flip_angle < 90.0))
        throw OptionError("boundary.flip_angle must be in [0, 90) degrees, got " + std::to_string(b.flip_angle));
    if (!(b.hausdorff >= 0.0) || !std::isfinite(b.hausdorff))
        throw OptionError("boundary.hausdorff must be a finite number >= 0, got " + std::to_string(b.hausdorff));
    if (!(b.feature_angle > 0.0 && b.feature_angle < 180.0))
        throw OptionError("boundary.feature_angle must be in (0, 180) degrees, got " + std::to_string(b.feature_angle));
}

BoundaryOptions effective_boundary(const BoundaryOptions& b) {
    BoundaryOptions e = b;
    if (e.mode == BoundaryMode::hausdorff && e.hausdorff == 0.0) e.mode = BoundaryMode::constrained;
    return e;
}

void validate_size_options(const SizeOptions& s, bool implied) {
    if (s.keep_input && s.field)
        throw OptionError("sizes.keep_input and sizes.field exclude each other (keep_input takes ℓ from the input)");
    if (!s.active() && !implied && (s.shortest != 0 || s.longest != 0))
        throw OptionError("sizes.shortest/sizes.longest need sizes.field or sizes.keep_input");
    if (s.shortest != 0 && !(s.shortest > 0 && s.shortest <= 1))
        throw OptionError("sizes.shortest must be in (0, 1], got " + std::to_string(s.shortest));
    if (s.longest != 0 && !(s.longest >= 1 && std::isfinite(s.longest)))
        throw OptionError("sizes.longest must be a finite number >= 1, got " + std::to_string(s.longest));
}

void validate_parallel_options(const ParallelOptions& p) {
    if (p.threads < 0) throw OptionError("parallel.threads must be >= 0 (0 = all cores), got " + std::to_string(p.threads));
    if (p.speculative_min_tets < 0)
        throw OptionError("parallel.speculative_min_tets must be >= 0, got " + std::to_string(p.speculative_min_tets));
}

}  // namespace remesh

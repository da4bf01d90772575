#pragma once
// The one translation of the user-facing option parts (remesh/options.hpp)
// into the options of the passes and the operations' context. Static
// improvement (schedule/improve.cpp) and the dynamic repair
// (dynamic/dynamic_mesher.cpp) both configure their passes here, so that an
// option means the same in both.
#include "ops/edge_contraction.hpp"
#include "ops/operation.hpp"
#include "ops/smoothing.hpp"
#include "passes/topological_pass.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/options.hpp>
#include <remesh/quality.hpp>

namespace remesh {

/// The options of each pass, as one set.
struct PassSettings {
    OperationOptions operations;  ///< which passes run
    SmoothingOptions smooth;
    TopologicalPassOptions topo;
    ContractionOptions contract;
    InsertionOptions insert;

    bool topological() const { return operations.any_topological(); }
};

/// The passes' options for `boundary` and `operations`. Switching smoothing
/// off also switches off the smoothing inside contraction and insertion; the
/// insertion's cavity improvement uses the same topological flips as the
/// topological pass.
PassSettings pass_settings(const BoundaryOptions& boundary, const OperationOptions& operations);

/// The operations' context for an objective, a boundary and a thread count:
/// the boundary fold angle of BoundaryOptions::flip_angle (quadric mode only);
/// statistics, logger, size limits and acceptance tests are the caller's.
OpContext operation_context(const QualityOptions& quality, const BoundaryOptions& boundary, int threads);

/// Checks of the shared option parts; each error names the field by its path
/// in ImproveOptions and DynamicOptions ("boundary.quadric_scale", ...).
/// @throws OptionError
void validate_quality_options(const QualityOptions& quality);
void validate_boundary_options(const BoundaryOptions& boundary);
/// The boundary options a run uses: the hausdorff mode with ε = 0 is the
/// constrained mode (the surface may not move), so that it reproduces the
/// exact-boundary results bit for bit.
BoundaryOptions effective_boundary(const BoundaryOptions& boundary);
/// `implied`: size control runs without sizes.field or sizes.keep_input (the
/// static schedule's tensor size control), so a range may be given.
void validate_size_options(const SizeOptions& sizes, bool implied = false);
void validate_parallel_options(const ParallelOptions& parallel);

}  // namespace remesh

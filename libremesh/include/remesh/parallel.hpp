#pragma once
/// @file parallel.hpp
/// @brief Thread control of the library's whole-mesh loops.
///
/// Every option struct with a `threads` field (QualityOptions, ClassificationOptions,
/// TetMesh::from_data's argument, ...) follows one convention: 0 means
/// OpenMP's default for the calling thread (all cores, or OMP_NUM_THREADS when
/// it is set, or whatever the application last passed to
/// omp_set_num_threads); N > 0 means exactly N threads. The library applies
/// the count with `num_threads` clauses on its own parallel regions and never
/// changes OpenMP's global settings, so one call cannot leak its choice into
/// the next.
///
/// The thread count never changes a result: work is split into chunks whose
/// size does not depend on it, and partial results are combined in chunk
/// order (sums of doubles included), so output is bit-identical for 1, 2 or
/// any number of threads.

#include <remesh/export.hpp>

#include <string>

namespace remesh {

/// @brief Threads a library loop uses when @p requested threads are asked for:
/// @p requested if > 0, else OpenMP's default (omp_get_max_threads()); always 1
/// in a build without OpenMP.
REMESH_API int resolve_threads(int requested);

/// @brief True if the library was built with OpenMP.
REMESH_API bool openmp_enabled();

/// @brief How the local passes of improve_mesh and of the dynamic step visit
/// their candidates (ImproveOptions / DynamicOptions::pass_scheduling).
/// speculative: in speculative rounds — candidates tested in parallel on
/// per-thread mesh copies, committed in a fixed order (docs/parallel.md); the
/// result is the same for any thread count but follows another hill-climbing
/// path than sequential. sequential: one candidate after another. automatic:
/// speculative from speculative_min_tets tets, a choice made from the mesh,
/// never from the thread count.
enum class PassScheduling { automatic, sequential, speculative };
/// @brief "auto", "sequential" or "speculative": the value of the CLI's
/// --passes and of the Python module's passes= keyword.
REMESH_API const char* pass_scheduling_name(PassScheduling s);
/// @brief Inverse of pass_scheduling_name.
/// @throws OptionError listing the valid names.
REMESH_API PassScheduling parse_pass_scheduling(const std::string& name);

/// @brief Whether passes over a mesh of @p tets tets run in speculative rounds
/// under @p mode (automatic: from @p min_tets tets on).
inline bool uses_speculative_rounds(PassScheduling mode, long tets, long min_tets) {
    return mode == PassScheduling::speculative || (mode == PassScheduling::automatic && tets >= min_tets);
}

}  // namespace remesh

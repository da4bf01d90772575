#pragma once
// The dynamic improvement schedule (reference ch. 8, Listing 8.1): repair each
// bad tet with passes of increasing disruptiveness over a growing set A,
// changing as little of the mesh as possible.
#include "dynamic/quality_bound.hpp"
#include "ops/operation.hpp"
#include "passes/pass_settings.hpp"

#include <vector>

namespace remesh {

struct DynamicScheduleOptions {
    QualityBound bound;
    int max_rounds = 10;                   ///< Listing 8.1: iterations of ImproveTet
    long max_tets = 0;                     ///< work cap: no ImproveTet (or round of one) starts above this many tets (0 = none)
    /// Work cap: what the repairs may still spend, in ImproveTet work (the
    /// sizes of A summed over the passes run) of the calls that changed the
    /// mesh; no ImproveTet (or round of one) starts once it is spent.
    /// < 0: none.
    long work_budget = -1;
    double topological_mean_gain = 0.005;  ///< §8.2.1
    PassSettings passes{};  ///< which passes run, and their options (passes/pass_settings.hpp)
};

struct DynamicScheduleResult {
    long bad_before = 0;  ///< tets out of bounds when the schedule started
    long attempted = 0;   ///< ImproveTet calls
    long repaired = 0;    ///< calls that succeeded
    long failed = 0;      ///< calls that did not bring A within bounds
    long abandoned = 0;   ///< of those, calls undone because an operation threw (mesh restored)
    long capped = 0;      ///< bad tets not attempted (or cut short) because the mesh reached max_tets
    /// Bad tets not attempted because a failed ImproveTet's set A held them
    /// and left them bad (counted in failed, not in attempted).
    long covered = 0;
    long work = 0;  ///< ImproveTet work of the calls that changed the mesh (DynamicScheduleOptions::work_budget)
};

/// DynamicImproveMesh: every bad tet (worst first) that still exists and is
/// still bad gets ImproveTet, unless a failed call's set A held it and left it
/// bad (covered: that call already worked on it) or a work cap is reached.
/// Unlike Listing 8.1, a failure does not stop the schedule: the remaining
/// bad tets are still attempted, and the caller learns how many stayed bad. `ctx` carries the objective, statistics and the
/// caller's acceptance test (frozen regions, size limits).
/// With `spec` and at least kInsertionSpeculativeMin bad tets, the ImproveTet
/// calls run in speculative rounds (ops/speculative_rounds.hpp): the result
/// is the same for any thread count (another path than without `spec`).
/// `candidates`, if given: a superset of the bad tets (a scan's list),
/// which spares the whole-mesh pass that otherwise finds them.
DynamicScheduleResult dynamic_improve_mesh(TetMesh& mesh, const DynamicScheduleOptions& opt, const OpContext& ctx,
                                           SpeculativeRounds* spec = nullptr,
                                           const std::vector<TetId>* candidates = nullptr);

}  // namespace remesh

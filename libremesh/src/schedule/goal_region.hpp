#pragma once
// Goal-driven runs: the part of the mesh an angle goal asks to change.
// With --min-angle/--max-angle goals the schedule's passes work on the tets
// that miss the goal, so that a run costs in proportion to what misses the
// goal, not to the mesh (ImproveTuning::goal_focus).
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

/// The live tets with a dihedral angle (dihedral_angles(quality, ...): in
/// isotropic space under a tensor, as the quality summary measures them)
/// below min_deg or above max_deg, in handle order; the same for any thread
/// count.
std::vector<TetId> tets_missing_angle_goal(const TetMesh& mesh, const QualityOptions& quality, double min_deg,
                                           double max_deg, int threads);

/// The tet quality (quality.measure) from which a tet surely meets the
/// angle goals [min_deg, max_deg]: for the (biased) minimum sine,
/// max(sin(min_deg), bias·sin(max_deg)) — an acute angle θ has sine
/// sin θ ≥ sin(min_deg), an obtuse one bias·sin θ ≥ bias·sin(max_deg). +inf
/// (no such value) for the other measures, for max_deg below 90° (an acute
/// angle above it has a large sine) and, conservatively, under a tensor.
double goal_sufficient_quality(const QualityOptions& quality, double min_deg, double max_deg);

}  // namespace remesh

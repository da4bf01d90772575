#pragma once
/// @file runner.hpp
/// @brief Runs a scene: builds the simulation, steps it, measures every step
/// and writes the outputs (VTU frames + .pvd, steps.csv, physics.csv,
/// summary.json). Never prints; progress goes through a callback.

#include <elastic_sim/scene.hpp>
#include <elastic_sim/simulation.hpp>

#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace elastic_sim {

/// @brief Mesh quality and physics measured after a step (one CSV row).
struct StepStats {
    long step = 0;
    double time = 0.0;
    double min_dihedral = 0.0;       ///< degrees, over all tets
    double max_dihedral = 0.0;       ///< degrees
    long inverted = 0;               ///< tets with exact orient3d ≤ 0
    long tets = 0;
    double remeshed_volume_step = 0.0;        ///< remeshed volume / current total volume, this step
    double remeshed_volume_cumulative = 0.0;  ///< Σ of the above over the run
    EnergyBreakdown energy;
    double min_J = 0.0, max_J = 0.0;
    Vec3 momentum = Vec3::Zero();
    Vec3 center_of_mass = Vec3::Zero();
    Vec3 extent = Vec3::Zero();      ///< bounding box size of the body
    StepReport report;               ///< what the step did (zero for step 0)
};

/// @brief Options of one run (command-line overrides of the scene).
struct RunOptions {
    std::string out_dir;                 ///< created if missing
    std::optional<long> steps;           ///< overrides the scene's duration
    std::optional<std::string> remesh;   ///< overrides scene.remesh.mode
    bool write_files = true;             ///< false: measure only (tests)
    /// Called after every step (and once for step 0 with an empty report).
    std::function<void(const StepStats&, long total_steps)> progress;
};

/// @brief The outcome of a run (also written as summary.json).
struct RunSummary {
    std::string scene;
    long steps = 0;
    long vertices = 0, tets = 0;
    double wall_seconds = 0.0, sim_seconds = 0.0, remesh_seconds = 0.0;
    double steps_per_second = 0.0;          ///< steps / sim_seconds (physics only)
    double mean_newton_iterations = 0.0;
    int max_newton_iterations = 0;
    long unconverged_steps = 0;
    long substeps = 0;                      ///< beyond one per step
    double min_dihedral = 0.0, max_dihedral = 0.0;  ///< extremes over all written steps
    long max_inverted = 0;
    double max_prescribed_error = 0.0;
    double initial_energy = 0.0, final_energy = 0.0;
    double remeshed_volume_cumulative = 0.0;
    Vec3 initial_extent = Vec3::Zero(), min_extent = Vec3::Zero(), final_extent = Vec3::Zero();
    Vec3 initial_com = Vec3::Zero(), final_com = Vec3::Zero();
    double min_com_along_gravity = 0.0;      ///< lowest COM height (against gravity)
    double rebound_com_along_gravity = 0.0;  ///< highest COM height after the lowest point
    double min_J = 0.0;                      ///< smallest J over the run
    /// Final max |‖x − c‖ − R₀| / R₀ over boundary vertices (c: centre of mass,
    /// R₀: initial mean boundary radius): how far a ball is from its original
    /// sphere at the end (the dent of Fig. 9.9; meaningful for ball scenes).
    double sphere_deviation = 0.0;
    std::vector<StepStats> history;          ///< every step, step 0 first
};

/// @brief The remesh hook for a mode: NullRemeshHook for "none", a
/// DynamicRemeshHook (remesh::DynamicMesher) for "dynamic" and "static"
/// (the static schedule stopped once the scene's angle bounds hold, §9.4).
/// @throws SceneError for an unknown mode.
std::shared_ptr<RemeshHook> make_remesh_hook(const Scene& scene, const std::string& mode);

/// @brief Measures the current state of @p sim.
StepStats measure(const Simulation& sim);

/// @brief Runs @p scene.
/// @throws SceneError on scene problems, remesh::IoError on output problems,
///         SimulationError on impossible physics input.
RunSummary run_scene(const Scene& scene, const RunOptions& options);

/// @brief summary.json text of a run.
std::string summary_to_json(const RunSummary& s);

}  // namespace elastic_sim

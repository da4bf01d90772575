#pragma once
/// @file scene.hpp
/// @brief Scene files (JSON): mesh, material, time step, planes and their
/// motion, prescribed vertices and their paths, remeshing and output
/// options. See scenes/README.md for the format.

#include <elastic_sim/simulation.hpp>

#include <remesh/mesh_data.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace elastic_sim {

/// @brief A bad scene file. what() reads "FILE: KEY.PATH: problem".
class SceneError : public std::runtime_error {
public:
    SceneError(const std::string& file, const std::string& key, const std::string& problem)
        : std::runtime_error(file + ": " + (key.empty() ? "" : key + ": ") + problem), m_key(key) {}
    /// @brief The key path, e.g. "planes[1].normal" (empty for the whole file).
    const std::string& key() const { return m_key; }

private:
    std::string m_key;
};

/// @brief A built-in generated mesh.
struct GeneratedMesh {
    std::string kind;                   ///< "ball" or "bar"
    double radius = 1.0;                ///< ball radius
    int cells = 6;                      ///< ball: cells per half-axis
    Vec3 size = Vec3(3.0, 1.0, 1.0);    ///< bar extents (from the origin)
    std::array<int, 3> bar_cells{{12, 4, 4}};  ///< bar cells per axis
};

/// @brief Where the body's mesh comes from and how it is placed.
struct MeshSpec {
    std::string file;                     ///< resolved path of a mesh file (empty: generated)
    std::optional<GeneratedMesh> generate; ///< used when file is empty
    double scale = 1.0;                   ///< applied first (about the origin)
    Vec3 translate = Vec3::Zero();        ///< applied after scaling
    /// Improve the placed mesh with the static schedule before the run
    /// ("improve": true or {"min_dihedral", "max_dihedral", "time_limit"}):
    /// it stops once every dihedral angle is within the goal.
    bool improve = false;
    double improve_min_dihedral = 25.0, improve_max_dihedral = 140.0, improve_time_limit = 60.0;
};

/// @brief Which vertices a prescribed group takes (evaluated on the placed mesh).
struct Selection {
    std::vector<int> ids;                 ///< explicit vertex indices
    std::optional<std::array<Vec3, 2>> box;  ///< vertices inside [min, max]
    std::optional<Vec3> nearest;          ///< the boundary vertex nearest to this point
};

/// @brief A prescribed group before its vertices are resolved.
struct PrescribedSpec {
    std::string name;
    Selection select;
    PrescribedMotion motion;
    double release_time = std::numeric_limits<double>::infinity();
};

/// @brief Remeshing options (scene key "remesh").
struct RemeshSpec {
    std::string mode = "none";   ///< "none", "static" or "dynamic"
    double min_dihedral = 10.0;  ///< degrees
    double max_dihedral = 170.0; ///< degrees
    /// "quadric" (boundary vertices slide near the surface), "constrained"
    /// (only on flat facets / straight segments) or "fixed" (§3.2.4-3.2.5).
    std::string boundary = "quadric";
    bool smoothing = true;           ///< the mesher's smoothing pass (§8.1)
    bool boundary_insertion = true;  ///< vertex insertion on boundary faces
};

/// @brief Output options.
struct OutputSpec {
    int every = 1;     ///< write a VTU frame every this many steps
    bool vtu = true;   ///< write VTU frames and the .pvd collection
};

/// @brief A parsed scene.
struct Scene {
    std::string name;
    std::string file;                  ///< the scene file (for messages)
    MeshSpec mesh;
    SimulationOptions options;         ///< physics; options.prescribed is filled by resolve_prescribed
    std::vector<PrescribedSpec> prescribed;
    double duration = 1.0;             ///< simulated time [s]
    RemeshSpec remesh;
    OutputSpec output;

    /// @brief Number of steps for the duration (rounded to nearest).
    long steps() const;
};

/// @brief Reads and validates a scene file. Relative mesh paths are looked up
/// next to the scene file, then in its parent directory, then in the
/// working directory; a missing file falls back to "fallback" if given.
/// @throws SceneError naming the key and the problem.
Scene load_scene(const std::string& path);

/// @brief Parses scene JSON text; @p base_dir anchors relative mesh paths.
/// @throws SceneError (with @p file_name as FILE).
Scene parse_scene(const std::string& text, const std::string& file_name, const std::string& base_dir);

/// @brief The body mesh of the scene: loaded or generated, then placed.
/// @throws SceneError if the mesh cannot be read.
remesh::MeshData build_scene_mesh(const Scene& scene);

/// @brief Resolves the prescribed selections on @p mesh into options.prescribed.
/// @throws SceneError if a selection is empty or out of range.
SimulationOptions resolve_prescribed(const Scene& scene, const remesh::MeshData& mesh);

/// @brief Structured bar [0,size] with cells per axis, 6 tets per cell (Kuhn).
remesh::MeshData generate_bar(const Vec3& size, const std::array<int, 3>& cells);

/// @brief Ball of the given radius: a (2 cells)³ Kuhn grid of [−1,1]³ mapped
/// radially onto the ball (p ↦ p ‖p‖∞/‖p‖₂).
remesh::MeshData generate_ball(double radius, int cells);

}  // namespace elastic_sim

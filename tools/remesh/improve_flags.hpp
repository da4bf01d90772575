#pragma once
// The options of `remesh improve`, shared with `remesh-mpi improve`: one
// vocabulary of flags for the static schedule, parsed in one place.
#include "cli.hpp"

#include <remesh/improve.hpp>
#include <remesh/tet_mesh.hpp>

#include <string>
#include <vector>

namespace remesh::cli {

/// The flags' values.
struct ImproveArgs {
    std::string input, output, stats;
    std::string measure = "biasedminsine";
    std::string boundary = "constrained";
    double bias = 0.7;
    double min_angle = 0, max_angle = 180, time_limit = 0, min_relative_gain = 0.01;
    double quadric_offset = 0.8, quadric_scale = 500;
    double hausdorff = 1e-3, feature_angle = 45.0;
    bool hausdorff_abs = false;
    bool no_smoothing = false, no_edge_removal = false, no_face_removal = false, no_multiface = false;
    bool no_flip22 = false, no_boundary_edge_removal = false, quiet = false, check = false;
    bool no_contraction = false, no_insertion = false, no_boundary_insertion = false, no_resize_escape = false,
         no_goal_focus = false, smooth_past_goal = false;
    // size control
    std::string size, size_field, size_array, size_ramp, size_point;
    std::vector<double> size_range;  // s,l
    double size_relax = 0;
    long long seed = 0;
    bool parallel_passes = false;
    std::string passes = "auto";
    bool keep_sizes = false, no_size_phase = false;
    // anisotropy (ch. 7)
    std::string tensor;
    bool no_tensor_sizes = false;
    int tensor_stages = 1;
    int threads = 0;
};

/// Adds every improvement flag (not the input and -o) to `sub`.
void add_improve_flags(CLI::App* sub, ImproveArgs& a);

/// The options the flags give that do not depend on the mesh.
/// @throws OptionError naming the flag.
ImproveOptions improve_options(const ImproveArgs& a);

/// True if a flag needs the mesh (size fields and tensors): apply_mesh_options.
bool has_mesh_options(const ImproveArgs& a);

/// The size field and tensor of the flags for `mesh`.
void apply_mesh_options(ImproveOptions& o, const ImproveArgs& a, const TetMesh& mesh);

}  // namespace remesh::cli

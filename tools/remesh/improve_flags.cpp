// The flags of `remesh improve` (improve_flags.hpp).
#include "improve_flags.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/size_field.hpp>
#include <remesh/tensor_field.hpp>

#include <cmath>
#include <cstdint>

namespace remesh::cli {

namespace {

// The library's size spec (parse_size_field) behind one flag: its errors name the flag.
std::string size_spec(const std::string& flag, const std::string& value) {
    if (flag == "--size-ramp") return "ramp:" + value;
    if (flag == "--size-point") return "point:" + value;
    return value;
}

// The size options, checked for consistency before the mesh is read.
void check_size_options(const ImproveArgs& a) {
    const int fields = !a.size.empty() + !a.size_field.empty() + !a.size_ramp.empty() + !a.size_point.empty();
    if (fields > 1) throw OptionError("choose one of --size, --size-field, --size-ramp and --size-point");
    if (a.keep_sizes && fields)
        throw OptionError("--keep-sizes keeps the input's median edge length; it cannot be combined with a size target");
    const bool tensor_sizes = !a.tensor.empty() && !a.no_tensor_sizes;
    if (!a.size_range.empty() && !fields && !a.keep_sizes && !tensor_sizes)
        throw OptionError("--size-range needs --size, --size-field, --size-ramp, --size-point, --keep-sizes or --tensor");
    if (a.size_relax != 0 && !fields && !a.keep_sizes && !tensor_sizes)
        throw OptionError("--size-relax needs --size, --size-field, --size-ramp, --size-point, --keep-sizes or --tensor");
    if (a.size_relax != 0 && !(a.size_relax >= 1 && std::isfinite(a.size_relax)))
        throw OptionError("--size-relax: need a factor >= 1, got " + std::to_string(a.size_relax));
    if (a.no_size_phase && !fields && !tensor_sizes) throw OptionError("--no-size-phase needs a size target or --tensor");
    if (a.no_tensor_sizes && a.tensor.empty()) throw OptionError("--no-tensor-sizes needs --tensor");
    if (a.tensor_stages != 1 && a.tensor.empty()) throw OptionError("--tensor-stages needs --tensor");
    if (!a.size_array.empty() && a.size_field.empty()) throw OptionError("--size-array needs --size-field FILE.vtu");
    // The lambdas capture copies: C++17 does not let a lambda capture a
    // structured binding (GCC accepts it, clang rejects it).
    for (const auto& [flag, value] : {std::pair{"--size", a.size}, {"--size-ramp", a.size_ramp}, {"--size-point", a.size_point}})
        if (!value.empty()) with_flag(flag, [&, flag = flag, value = value] { check_size_spec(size_spec(flag, value)); });
}

// Builds the size field of the options for `mesh` (empty if none).
SizeField make_size_field(const ImproveArgs& a, const TetMesh& mesh) {
    if (!a.size_field.empty()) return load_size_field(a.size_field, mesh.to_data(), a.size_array);
    // Copies in the captures, as in check_size_options.
    for (const auto& [flag, value] : {std::pair{"--size", a.size}, {"--size-ramp", a.size_ramp}, {"--size-point", a.size_point}})
        if (!value.empty()) return with_flag(flag, [&, flag = flag, value = value] { return parse_size_field(size_spec(flag, value), mesh); });
    return {};
}

}  // namespace

void add_improve_flags(CLI::App* sub, ImproveArgs& a_) {
    ImproveArgs* a = &a_;
    sub->add_option("--measure", a->measure, "Objective: minsine|biasedminsine|vlrms3|radiusratio|sqrtradiusratio")
        ->capture_default_str();
    sub->add_option("--bias", a->bias, "Factor on obtuse-angle sines for biasedminsine")->capture_default_str();
    sub->add_option("--min-angle", a->min_angle, "Stop once every dihedral angle is at least this (degrees)");
    sub->add_option("--max-angle", a->max_angle, "... and at most this (degrees)");
    sub->add_option("--time-limit", a->time_limit, "Stop the improvement after this many seconds (checked between operations; reading and writing come on top)");
    sub->add_option("--min-relative-gain", a->min_relative_gain,
                    "On meshes of >= 2000 tets a round must raise the worst quality or the thresholded means by this "
                    "fraction of their rise so far to count as progress (0 = Listing 4.5's absolute test)")
        ->capture_default_str();
    add_boundary_options(sub, a->boundary, a->hausdorff, a->hausdorff_abs, a->feature_angle, "the input surface");
    sub->add_option("--quadric-offset", a->quadric_offset, "Quadric smoothing alpha")->capture_default_str();
    sub->add_option("--quadric-scale", a->quadric_scale, "Quadric smoothing beta")->capture_default_str();
    sub->add_flag("--no-smoothing", a->no_smoothing, "Disable vertex smoothing");
    sub->add_flag("--no-edge-removal", a->no_edge_removal, "Disable edge removal");
    sub->add_flag("--no-face-removal", a->no_face_removal, "Disable face removal (2-3 flips and multi-face)");
    sub->add_flag("--no-multiface", a->no_multiface, "Disable multi-face removal, keep 2-3 and 2-2 flips");
    sub->add_flag("--no-flip22", a->no_flip22, "Disable 2-2 flips on flat boundaries");
    sub->add_flag("--no-boundary-edge-removal", a->no_boundary_edge_removal, "Disable removal of flat boundary edges");
    sub->add_flag("--no-contraction", a->no_contraction, "Disable edge contraction");
    sub->add_flag("--no-insertion", a->no_insertion, "Disable vertex insertion");
    sub->add_flag("--no-boundary-insertion", a->no_boundary_insertion, "Insert vertices only inside the domain");
    sub->add_flag("--no-resize-escape", a->no_resize_escape,
                  "At a plateau below 40 / above 140 degrees, do not retry from a size-regularized mesh");
    sub->add_flag("--no-goal-focus", a->no_goal_focus,
                  "With --min-angle/--max-angle, run the whole-mesh schedule from the start instead of working first "
                  "on the tets that miss the goal");
    sub->add_flag("--smooth-past-goal", a->smooth_past_goal,
                  "With --min-angle/--max-angle, smooth every vertex to its optimum instead of stopping once its tets "
                  "meet the goal (slower; leaves a margin beyond the goal for meshes that will deform)");
    sub->add_option("--size", a->size,
                    "Size control: ideal edge length L everywhere, or Fx = F times the median input edge length");
    sub->add_option("--size-field", a->size_field,
                    "Size control: ideal edge length per vertex from FILE (.vtu point array or text, one per line)");
    sub->add_option("--size-array", a->size_array, "Point array of the --size-field .vtu (default: 'size' or the only one)");
    sub->add_option("--size-ramp", a->size_ramp,
                    "Size control: AXIS:L0:L1[:C0:C1], length L0 at C0 to L1 at C1 along x|y|z (default: the mesh extent)");
    sub->add_option("--size-point", a->size_point,
                    "Size control: X,Y,Z:NEAR:FAR:RADIUS, length NEAR at the point growing to FAR at distance RADIUS");
    sub->add_option("--size-range", a->size_range,
                    "Acceptable lengths s,l as multiples of the ideal length (default 0.5,1.5; 1.0,2.5 with --keep-sizes)")
        ->delimiter(',')
        ->expected(2)
        ->type_name("S,L");
    sub->add_option("--size-relax", a->size_relax,
                    "The desperation pass may create lengths in [s/F, F*l] (default F = 3 with --keep-sizes, 1 otherwise)");
    sub->add_flag("--keep-sizes", a->keep_sizes,
                  "Improve without coarsening or refining: size limits around the median input edge length");
    sub->add_flag("--no-size-phase", a->no_size_phase, "With a size target: only limit edge lengths, no refine/coarsen phase");
    sub->add_option("--tensor", a->tensor,
                    "Anisotropy: scaling tensor E(x), quality and lengths measured in isotropic space: "
                    "stretch:AXIS:S | scale-center[:X,Y,Z] | sink[:X,Y,Z] | swirl[:X,Y,Z] | "
                    "sine[:along|normal[:S[:A[:L]]]] | matrix:XX,YY,ZZ,XY,YZ,XZ | FILE (per-vertex tensors)");
    sub->add_flag("--no-tensor-sizes", a->no_tensor_sizes,
                  "With --tensor and no size target: no isotropic-space size control (default: ideal length = "
                  "median physical input edge)");
    sub->add_option("--tensor-stages", a->tensor_stages,
                    "With --tensor and size control: approach E in N stages E^(k/N) (1 = at once; 0 = auto, "
                    "about x1.5 anisotropy per stage)")
        ->capture_default_str();
    sub->add_option("--seed", a->seed,
                    "Renumber the mesh by a permutation from N first: another deterministic hill-climbing path "
                    "(0 = none; same N, same output)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    add_passes_option(sub, a->passes, "the global passes");
    sub->add_flag("--parallel-passes", a->parallel_passes, "Same as --passes speculative");
    sub->add_option("--stats", a->stats, "Write run statistics as JSON to this file");
    sub->add_flag("--check", a->check, "Run the consistency checker after every pass (slow; debugging)");
    sub->add_flag("-q,--quiet", a->quiet, "Print only errors");
    add_threads_option(sub, a->threads);
}

ImproveOptions improve_options(const ImproveArgs& a_) {
    const ImproveArgs* a = &a_;
    ImproveOptions o;
    o.quality.measure = parse_measure(a->measure);
    o.quality.obtuse_bias = a->bias;
    o.parallel.threads = a->threads;
    o.boundary.mode = with_flag("--boundary", [&] { return parse_boundary_mode(a->boundary); });
    check_angle_flags(a->min_angle, a->max_angle);
    o.min_angle_goal = a->min_angle;
    o.max_angle_goal = a->max_angle;
    o.time_limit = a->time_limit;
    if (!(a->min_relative_gain >= 0 && a->min_relative_gain < 1))
        throw OptionError("--min-relative-gain: need a fraction in [0, 1), got " +
              std::to_string(a->min_relative_gain));
    o.advanced.min_relative_gain = a->min_relative_gain;
    o.boundary.quadric_offset = a->quadric_offset;
    o.boundary.quadric_scale = a->quadric_scale;
    o.boundary.hausdorff = a->hausdorff;
    o.boundary.hausdorff_absolute = a->hausdorff_abs;
    o.boundary.feature_angle = a->feature_angle;
    o.operations.smoothing = !a->no_smoothing;
    o.operations.edge_removal = !a->no_edge_removal;
    o.operations.face_removal = !a->no_face_removal;
    o.operations.multi_face_removal = !a->no_multiface && !a->no_face_removal;
    o.operations.flip_22 = !a->no_flip22;
    o.operations.boundary_edge_removal = !a->no_boundary_edge_removal;
    o.check_each_pass = a->check;
    o.operations.contraction = !a->no_contraction;
    o.operations.insertion = !a->no_insertion;
    o.operations.boundary_insertion = !a->no_boundary_insertion;
    o.advanced.resize_escape = !a->no_resize_escape;
    o.advanced.goal_focus = !a->no_goal_focus;
    o.advanced.smooth_past_goal = a->smooth_past_goal;
    check_size_options(*a);
    if (!a->size_range.empty()) {
        o.sizes.shortest = a->size_range[0];
        o.sizes.longest = a->size_range[1];
        if (!(o.sizes.shortest > 0 && o.sizes.shortest <= 1 && o.sizes.longest >= 1))
            throw OptionError("--size-range: need 0 < s <= 1 <= l, got " + std::to_string(o.sizes.shortest) +
                  "," + std::to_string(o.sizes.longest));
    }
    o.sizes.keep_input = a->keep_sizes;
    o.advanced.size_relaxation = a->size_relax;
    o.seed = static_cast<std::uint64_t>(a->seed);
    if (a->parallel_passes && a->passes == "sequential")
        throw OptionError("--parallel-passes and --passes sequential exclude each other");
    o.parallel.scheduling = a->parallel_passes ? PassScheduling::speculative : pass_scheduling(a->passes);
    o.advanced.size_control_phase = !a->no_size_phase;
    o.advanced.tensor_size_control = !a->no_tensor_sizes;
    o.advanced.tensor_stages = a->tensor_stages;
    return o;
}

bool has_mesh_options(const ImproveArgs& a) {
    return !a.size.empty() || !a.size_field.empty() || !a.size_ramp.empty() || !a.size_point.empty() ||
           !a.tensor.empty() || a.keep_sizes;
}

void apply_mesh_options(ImproveOptions& o, const ImproveArgs& a, const TetMesh& mesh) {
    o.sizes.field = make_size_field(a, mesh);
    if (!a.tensor.empty()) o.quality.tensor = parse_tensor_field(a.tensor, mesh.to_data());
}

}  // namespace remesh::cli

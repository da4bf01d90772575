#pragma once
/// @file options.hpp
/// @brief The option parts that static improvement (ImproveOptions,
/// improve.hpp) and dynamic improvement (DynamicOptions, dynamic.hpp) share:
/// one vocabulary for how the boundary may move, which operations run, size
/// limits and threads. Each is a plain struct with documented defaults; the
/// owner's validation function (validate_improve_options,
/// validate_dynamic_options) checks it and names the bad field by its path,
/// e.g. "sizes.shortest".

#include <remesh/boundary.hpp>
#include <remesh/parallel.hpp>
#include <remesh/size_field.hpp>

namespace remesh {

/// How boundary vertices may move and the boundary may be re-triangulated.
struct BoundaryOptions {
    /// fixed, constrained (along flat facets and straight segments; the
    /// domain is kept exactly), quadric (§3.2.5: along the surface's
    /// quadric, the domain may change slightly; a boundary vertex may also
    /// merge into a boundary neighbour of the same marker when the merged
    /// quadric allows, as a quadric move would) or hausdorff (the surface
    /// may move and be re-triangulated within `hausdorff` of the input
    /// surface, both ways; docs/hausdorff.md). improve_mesh's default is
    /// constrained, DynamicOptions' quadric (a deforming body's faces are not flat).
    BoundaryMode mode = BoundaryMode::constrained;
    double quadric_offset = 0.8;  ///< α of quadric smoothing (§3.2.5)
    double quadric_scale = 500.0;  ///< β of quadric smoothing (§3.2.5), >= 0
    /// Degrees, in [0, 90); with the quadric mode only. Boundary edge removal
    /// and 2-2 boundary flips also act on boundary edges whose two faces fold
    /// by up to this angle (and have the same marker), so that the surface
    /// triangulation can follow a shearing motion (a twisted bar's faces are
    /// helicoids: no two of their faces are coplanar, and without such flips
    /// the surface triangles only stretch). Each such flip moves the surface
    /// by the tet between the old and the new pair of faces; sharp features
    /// (faces meeting at more than this angle) are never flipped. 0 (the
    /// static default): exactly flat boundary edges only. DynamicOptions: 20.
    double flip_angle = 0.0;
    /// Hausdorff mode: the bound ε on the distance between the input surface
    /// and the surface the run makes, both ways, >= 0. Relative to the
    /// diagonal of the input surface's bounding box (DynamicOptions: of the
    /// surface at the start of each repair) unless hausdorff_absolute. 0:
    /// the surface may not move, the run is the constrained mode's exactly.
    double hausdorff = 1e-3;
    bool hausdorff_absolute = false;  ///< `hausdorff` is a length, not a fraction of the diagonal
    /// Hausdorff mode, degrees in (0, 180): boundary edges whose faces fold
    /// by more than this (or that separate markers) are features, kept as
    /// edges, the vertices inside a straight feature line move only along
    /// it, and the others on features (ends, junctions of three and more,
    /// bends) are corners, which never move (ClassificationOptions::
    /// feature_angle). Mmg's default, 45.
    double feature_angle = 45.0;

    /// DynamicOptions' default: quadric, with flips across folds of up to
    /// 20°; α and β as above.
    static BoundaryOptions deforming_body() {
        BoundaryOptions b;
        b.mode = BoundaryMode::quadric;
        b.flip_angle = 20.0;
        return b;
    }
};

/// Which local operations may run (reference ch. 3). Switching smoothing off
/// also switches off the smoothing inside contraction and insertion.
struct OperationOptions {
    bool smoothing = true;              ///< optimization-based vertex smoothing (§3.2)
    bool edge_removal = true;           ///< interior edge removal incl. 3-2 flips (§3.1.1)
    bool boundary_edge_removal = true;  ///< removal of boundary edges on flat (or, quadric, slightly folded) regions
    bool face_removal = true;           ///< 2-3 flips (§3.1.2)
    bool multi_face_removal = true;     ///< m-face removal (§3.1.2); part of face removal: needs face_removal
    bool flip_22 = true;                ///< 2-2 flips on flat (or slightly folded) boundaries
    bool contraction = true;            ///< edge contraction (§3.3)
    bool insertion = true;              ///< vertex insertion with optimal cavities (§3.4)
    bool boundary_insertion = true;     ///< insertion at boundary-face barycenters and boundary-edge midpoints (§4.2.4)

    /// Every topological flip off or on at once (edge, face, multi-face and
    /// boundary edge removal, 2-2 flips).
    void set_topological(bool on) {
        edge_removal = boundary_edge_removal = face_removal = multi_face_removal = flip_22 = on;
    }
    /// True if any topological flip is on (multi-face removal runs as part of face removal).
    bool any_topological() const { return edge_removal || boundary_edge_removal || face_removal || flip_22; }
};

/// Size limits (reference ch. 6): with an ideal edge length ℓ(x), no
/// operation may create an edge outside [shortest·ℓ, longest·ℓ] (at the
/// edge's midpoint, measured in isotropic space under a tensor, ch. 7) or
/// move an edge further out of that range (exact rule:
/// libremesh/src/size/size_limits.hpp). Off (the default) when `field` is
/// empty and `keep_input` is false.
struct SizeOptions {
    /// ℓ(x) (size_field.hpp: constant, ramp, near a point, per-vertex values,
    /// a callback). improve_mesh first runs its size-control phase (§6.3:
    /// contract short edges, split long ones) unless
    /// ImproveOptions::advanced.size_control_phase is off.
    SizeField field;
    /// ℓ = the median input edge length (limits only, no coarsening or
    /// refining phase). Excludes `field`.
    bool keep_input = false;
    /// s of eq. 6.1, 0 < s <= 1; 0 = default: 0.5, or 1.0 for improve_mesh
    /// with keep_input.
    double shortest = 0.0;
    /// l of eq. 6.1, l >= 1; 0 = default: 1.5, or 2.5 for improve_mesh with keep_input.
    double longest = 0.0;

    bool active() const { return keep_input || !field.empty(); }
};

/// Threads and the order in which passes visit their candidates
/// (parallel.hpp). No choice here changes a result for a given `scheduling`:
/// output is the same for any thread count.
struct ParallelOptions {
    /// Threads of the passes' speculative rounds and of whole-mesh work
    /// (the mesh build, quality summaries, boundary classification):
    /// 0 = OpenMP's default (all cores, OMP_NUM_THREADS respected), N > 0 =
    /// exactly N. A tensor callback (tensor_field.hpp) or size callback is
    /// then called from several threads at once and must be thread-safe.
    int threads = 0;
    /// speculative: candidates tested in parallel on per-thread mesh copies
    /// from the round-start state, committed in a fixed order
    /// (docs/parallel.md) — another hill-climbing path than the sequential
    /// passes', the same for any thread count. sequential: one candidate
    /// after another. automatic (default): speculative on meshes of at least
    /// speculative_min_tets tets (counted at the start of the run or step),
    /// sequential below — a choice that never depends on the thread count.
    PassScheduling scheduling = PassScheduling::automatic;
    long speculative_min_tets = 100000;  ///< see scheduling, >= 0
};

}  // namespace remesh

#pragma once
/// @file mesh_part.hpp
/// @brief One piece of a mesh split over several processes (or over several
/// calls), and its improvement with the faces it shares with the other
/// pieces frozen. No MPI here: the distributed driver (distributed.hpp)
/// moves parts between ranks; this is what one rank does with its part.

#include <remesh/export.hpp>
#include <remesh/improve.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <array>
#include <cstdint>
#include <vector>

namespace remesh {

/// A vertex with no global id yet (created by the last improvement).
inline constexpr std::int64_t kNoGlobalId = -1;

/// One part of a mesh distributed over several parts.
struct MeshPart {
    /// The part's tets with local numbering; `faces` holds the marked faces
    /// of the global mesh's boundary that lie in this part (any marker, 0
    /// included); faces shared with other parts are not listed here.
    MeshData mesh;
    /// Per point: the vertex's id in the global mesh, the same in every part
    /// that holds the vertex (kNoGlobalId for vertices improve_part created
    /// or moved; the driver numbers them).
    std::vector<std::int64_t> global_ids;
    /// Per point: prescribed vertices, never moved or removed (empty = none).
    std::vector<std::uint8_t> fixed;
    /// The faces this part shares with another part (local vertex ids), and
    /// per face the part on its other side.
    std::vector<std::array<VertexId, 3>> interface_faces;
    std::vector<int> interface_parts;
};

/// Improves a part with its interfaces frozen: the interface faces and their
/// vertices stay exactly as they are (every operation that would change one
/// is rolled back), so that the improved parts still fit together. Everything
/// else runs as in improve_mesh (boundary modes fixed, constrained and
/// quadric; the hausdorff mode is not supported for parts). An angle goal
/// (min_angle_goal, max_angle_goal) asks about the tets with no vertex on an
/// interface face: the goal is met, and the goal-focused passes work, on
/// those; the tets at the interfaces are the band that the driver's next
/// round improves inside a part. Interface and
/// fixed vertices keep their global ids; every other vertex comes back with
/// kNoGlobalId. Interface faces come back in their order. If the
/// improvement itself throws, the part is left unspecified.
/// @throws OptionError on bad options (as validate_improve_options, and the
///         hausdorff mode); InvalidMeshError if the part is not a valid mesh,
///         an array has the wrong size, or an interface face is not a
///         boundary face of the part.
REMESH_API ImproveResult improve_part(MeshPart& part, const ImproveOptions& options = {}, const Logger& logger = {},
                                      const ProgressCallback& progress = {});

/// The part as a TetMesh. A part may touch itself at a vertex (the vertex's
/// tets in the part form several fans); such a vertex gets one copy per fan,
/// appended after the part's points (vertex i < points.size() is point i).
/// @throws InvalidMeshError as TetMesh::from_data.
REMESH_API TetMesh part_tet_mesh(const MeshPart& part, int threads = 0);

/// The quality of the part's tets (summarize_quality of part.mesh; all zero
/// without tets).
REMESH_API QualitySummary part_quality(const MeshPart& part, const QualityOptions& quality = {}, int threads = 0);

}  // namespace remesh

#pragma once
/// @file distributed.hpp
/// @brief Distributed improvement on MPI (library libremesh_mpi, built with
/// the CMake option REMESH_MPI). ParMmg's scheme with libremesh's schedule:
/// the dual graph of the tets is partitioned with PT-Scotch, every rank
/// improves its part with the interfaces frozen (improve_part), then the
/// interfaces move — the graph is partitioned again with heavy edges around
/// the old interfaces, and tets and vertices migrate with their data — and
/// the improvement repeats, so that every tet near an interface is improved
/// away from a frozen border at some iteration (docs/distributed.md).
///
/// Every function here is collective over `comm`: every rank calls it with
/// its own part. The host initializes MPI with MPI_THREAD_MULTIPLE (Debian's
/// PT-Scotch runs threads that call MPI) and finalizes it. Errors: a bad
/// input or option on any rank makes every rank throw DistributedError with
/// the same message (the first failing rank's), never a hang. The library
/// never prints: messages go to the Logger (on every rank; hosts usually
/// keep rank 0's). The result is the same for the same input, options and
/// number of ranks, for any thread count.

#include <remesh/error.hpp>
#include <remesh/export.hpp>
#include <remesh/improve.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_part.hpp>

#include <mpi.h>

#include <string>
#include <vector>

namespace remesh {

/// What failed on some rank, thrown on every rank with the same message.
class REMESH_API DistributedError : public Error {
public:
    DistributedError(int rank, const std::string& message)
        : Error("rank " + std::to_string(rank) + ": " + message), m_rank(rank), m_message(message) {}
    int failed_rank() const { return m_rank; }       ///< the lowest rank that failed
    const std::string& message() const { return m_message; }  ///< its message without the rank

private:
    int m_rank;
    std::string m_message;
};

struct DistributedOptions {
    ImproveOptions improve{};  ///< what each rank's improvement does (improve_part)
    /// Improvement rounds; every round after the first starts by moving the
    /// interfaces. Two rounds improve every tet away from a frozen border
    /// (round 1 the parts' interiors, round 2 the band around round 1's
    /// interfaces, which the repartition keeps away from the new ones); the
    /// third brings the quality within 1° of a single process on the test
    /// meshes (docs/distributed.md). >= 1.
    int iterations = 3;
    /// Stopping rule: from the second round on, stop when a round raised the
    /// global worst quality by less than this (the moved interfaces freed
    /// nothing worth another migration). 0 = always run `iterations` rounds.
    double min_gain = 1e-4;
    /// The band kept inside parts: tets within this many vertex rings of the
    /// old interfaces. The repartition weighs the dual-graph edges of these
    /// tets band_weight (others 1), so the new cut avoids them. >= 1.
    int band_layers = 2;
    int band_weight = 1000;  ///< >= 1
    double imbalance = 0.05;  ///< the partitioner's load imbalance ratio, in (0, 1)
    /// Every round improves the whole part (a restart of the schedule on
    /// each part). false: rounds after the first improve only the tets
    /// within band_layers + 1 vertex rings of the interfaces the previous
    /// round froze — a fraction of the work, but 1-4° short of a single
    /// process on cube10k, since round 1's parts stop short of a whole-mesh
    /// run in their interiors (docs/distributed.md).
    bool whole_rounds = true;
    /// Return the best round's mesh, not necessarily the last one's: a round
    /// is better than another if its worst quality is higher by more than
    /// min_gain, or, within min_gain, if its maximum dihedral angle is lower
    /// (then its minimum higher). With the worst tet pinned (by the surface)
    /// every later round ties on the objective, and its restart of the
    /// schedule may leave a larger maximum angle than the round before. The
    /// best round's parts are kept as a copy while later rounds run (the
    /// part's MeshPart, about a tenth of its improvement's peak).
    bool keep_best_round = true;
    bool final_check = true;  ///< end with check_distributed (throws if it fails)
};

/// Global figures of the distributed mesh (reduced over the ranks).
struct DistributedQuality {
    long tets = 0;
    double min_dihedral_deg = 180.0, max_dihedral_deg = 0.0;
    double worst_quality = 1.0;  ///< of ImproveOptions::quality's measure
};

/// One round of the driver, with figures of every rank.
struct DistributedRound {
    DistributedQuality after;  ///< after this round's improvement
    long interface_faces = 0;  ///< faces shared by two parts during the round (global count)
    long migrated_tets = 0;    ///< tets that changed rank before the round (global)
    long improved_tets = 0;    ///< tets the round's improvement worked on (whole parts, or the bands)
    double bytes_sent = 0;     ///< bytes all ranks sent to make this round's parts (face matching, graph, migration)
    double seconds = 0;        ///< wall time of the round (rank 0's clock)
    /// Per rank (index = rank): CPU seconds of the improvement and tets.
    std::vector<double> improve_cpu_seconds;
    std::vector<long> rank_tets;
};

struct DistributedResult {
    DistributedQuality before, after;
    std::vector<DistributedRound> rounds;
    int kept_round = 0;  ///< the round whose mesh was returned (1-based; keep_best_round)
    std::string stop_reason;
};

/// The global mesh's check (check_distributed).
struct DistributedCheck {
    long tets = 0, vertices = 0, boundary_faces = 0, interface_faces = 0;
    double volume = 0;  ///< sum of the tets' volumes
    std::vector<std::string> problems;  ///< every rank's, "rank R: ..."
    bool ok() const { return problems.empty(); }
};

/// Improves the distributed mesh: on return `part` is this rank's part of
/// the improved mesh, with its interface faces, their neighbour ranks and
/// global vertex ids (the interface numbering a simulator needs). The
/// input may be distributed any way (even all on one rank); parts are
/// re-balanced by the first partition.
/// @throws DistributedError on every rank if any rank fails.
REMESH_API DistributedResult improve_distributed(MPI_Comm comm, MeshPart& part, const DistributedOptions& options = {},
                                                 const Logger& logger = {});

/// Finds the faces each part shares with another (by global vertex ids) and
/// fills part.interface_faces / interface_parts.
/// @throws DistributedError if a face is shared by more than two parts.
REMESH_API void find_interfaces(MPI_Comm comm, MeshPart& part);

/// Checks the global mesh without gathering it: each part is a valid mesh
/// (check_mesh), every face on a part's boundary is either shared with
/// exactly one other part or on the global boundary, and shared vertices
/// have the same coordinates everywhere. The same report on every rank.
/// Parts must be what the driver makes: a part may touch itself at a vertex
/// but not along an edge (part_tet_mesh).
REMESH_API DistributedCheck check_distributed(MPI_Comm comm, const MeshPart& part);

/// Reads a distributed mesh: a .pvtu gives each rank its pieces (piece i to
/// rank i mod N: the whole mesh never sits on one rank; vertices of
/// different pieces are one vertex when their coordinates are equal); any
/// other format is read by rank 0 alone and scattered in contiguous blocks
/// of tets. @throws DistributedError on every rank if any rank fails.
REMESH_API MeshPart read_distributed(MPI_Comm comm, const std::string& path);

/// Writes the distributed mesh: path.pvtu with one piece per rank
/// (path_stem_R.vtu beside it; point arrays global_id, fixed; cell array
/// rank), or, for any other extension, the gathered mesh by rank 0.
REMESH_API void write_distributed(MPI_Comm comm, const std::string& path, const MeshPart& part);

/// The global mesh on rank `root` (vertices merged by global id, in
/// ascending id; tets in rank order); an empty MeshData on the others.
REMESH_API MeshData gather_mesh(MPI_Comm comm, const MeshPart& part, int root = 0);

/// Moves tets to the ranks given per local tet (destination[t] in [0, N)),
/// with their vertices and data: coordinates, global ids, point markers,
/// fixed flags, labels and boundary face markers. Interfaces are found
/// anew. Returns the bytes this rank sent.
REMESH_API double migrate(MPI_Comm comm, MeshPart& part, const std::vector<int>& destination);

}  // namespace remesh

#pragma once
// Partitioning the dual graph of the tets with PT-Scotch (internal header).
// Why PT-Scotch: the graph stays distributed (no rank ever holds all of it,
// unlike serial METIS), it is in Debian main (ParMETIS is not), and its
// random generator can be reset, so the same graph on the same number of
// ranks gives the same parts.
#include "distributed/mpi/comm.hpp"
#include "distributed/mpi/face_links.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace remesh::mpi {

/// A part in [0, N) per local tet. Dual-graph edges (shared faces) weigh
/// `heavy` when either tet has its `band` flag (set here or across the
/// face, FaceLinks::neighbor_flag), else 1. Collective; errors of the
/// partitioner go to *problem. The links are freed once the graph is
/// built: PT-Scotch's own copies of it set a rank's peak memory.
std::vector<int> partition_tets(const Comm& c, FaceLinks links, std::size_t tets,
                                const std::vector<std::uint8_t>& band, int heavy, double imbalance,
                                std::string* problem);

/// Renames parts to ranks so that as many tets as possible stay where they
/// are: greedy on the global count of tets per (part, current rank),
/// largest first, ties by part then rank (deterministic).
std::vector<int> parts_to_ranks(const Comm& c, const std::vector<int>& part);

}  // namespace remesh::mpi

#pragma once
// Per-rank steps of the driver between the collective ones (internal header).
#include "distributed/mpi/comm.hpp"

#include <remesh/distributed.hpp>

#include <cstdint>
#include <utility>
#include <vector>

namespace remesh::mpi {

/// Flags the tets within `layers` vertex rings of the part's interface
/// vertices: ring 1 = the tets at an interface vertex, ring k+1 = the tets
/// at a vertex of ring k. Every part flags its own side, so the band is
/// symmetric across each interface without communication.
std::vector<std::uint8_t> interface_band(const MeshPart& part, int layers);

/// Gives every vertex without a global id a new one: above every id in use,
/// numbered in rank order then local order. Collective.
void number_new_vertices(const Comm& c, MeshPart& part);

/// The global tet count, dihedral range and worst quality. Collective.
DistributedQuality global_quality(const Comm& c, const MeshPart& part, const QualityOptions& quality, int threads);

/// The global dihedral range (degrees) of the tets with no interface
/// vertex: what the round reached away from frozen borders. Collective.
std::pair<double, double> interior_angles(const Comm& c, const MeshPart& part, const QualityOptions& quality);

/// CPU seconds of this process so far (every thread), for the per-rank work.
double process_cpu_seconds();

}  // namespace remesh::mpi

#pragma once
// Volume of the intersection of two tets, and barycentric coordinates
// (internal header).
//
// These are the geometric kernels of the dynamic mesher's transfer maps: a
// per-tet field moves from an old tet to a new one in proportion to the
// volume they share, and a per-vertex field is interpolated at a new vertex
// with the barycentric weights of the old tet containing it.
//
// Robustness: the common inputs share vertices and faces (a new tet and the
// old tets of the cavity it fills). Coordinates are first taken relative to a
// vertex of one tet (exact for nearby points by Sterbenz' lemma, so far from
// the origin nothing is lost beyond the rounding of the inputs), and a point
// whose signed distance to a clipping plane is at most kTetPlaneTolerance
// times the size of the pair is treated as lying on the plane; a tet's own
// vertices are on its face planes exactly. So shared faces do not produce
// slivers, identical tets give their volume and face-adjacent tets give 0.
#include <remesh/types.hpp>

#include <array>

namespace remesh {

/// Distances to a clipping plane at most this times the largest coordinate
/// extent of the pair (after translation to a local origin) count as zero.
/// The clipper's rounding errors are a few 1e-16 of that extent; the margin
/// keeps vertices that are on a plane up to rounding from being cut off as
/// degenerate wedges (without it, caps occasionally split into several loops
/// on lattice inputs). The volume it can misattribute, a layer of that
/// thickness, is below the effect of the inputs' own rounding.
inline constexpr double kTetPlaneTolerance = 1e-13;

/// @brief Volume of a ∩ b for two non-degenerate tets of either orientation.
///
/// Exactly symmetric (tet_intersection_volume(a, b) == tet_intersection_volume(b, a)),
/// in [0, min(vol a, vol b)]. Identical tets, a tet and its pieces, tets meeting
/// in a face, edge or vertex give the exact answer up to one rounding of the
/// volume; in general position the overlaps of a tet with a 384-tet mesh
/// containing it sum to its volume within ~5e-14 relative. Slivers are as
/// accurate as their rounded inputs allow (~1e-6 relative for a tet 1e-11
/// thin). A degenerate (zero-volume) tet gives 0.
///
/// Method: fast paths (bounding boxes; a face plane of one tet with the other
/// on its outer side; one tet inside the other), otherwise the smaller tet is
/// clipped by the four face half-spaces of the larger as a polyhedron with
/// shared vertex indices (so every edge is cut once and the cap polygons
/// close up), and the volume follows from the divergence theorem.
double tet_intersection_volume(const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b);

/// @brief Barycentric coordinates of p in t (either orientation).
///
/// w[i] is the signed volume of t with vertex i replaced by p, divided by the
/// sum of the four such volumes, so Σ w = 1 up to one rounding and
/// Σ w[i]·t[i] = p. Each weight is computed from its own sub-volume, so a
/// point on a face gets a weight that is zero to rounding relative to the
/// tet, not to the coordinates' magnitude.
/// @throws std::invalid_argument if the sub-volumes sum to zero (a degenerate
///         tet, which a valid mesh does not contain) or are not finite.
std::array<double, 4> barycentric_coordinates(const std::array<Vec3, 4>& t, const Vec3& p);

/// Signed volume (b-a)x(c-a).(d-a) / 6 of a tet, computed relative to a.
double tet_signed_volume(const std::array<Vec3, 4>& t);

}  // namespace remesh

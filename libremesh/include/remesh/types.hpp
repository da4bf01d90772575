#pragma once
/// @file types.hpp
/// @brief Basic handle and vector types shared by all of libremesh.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

namespace remesh {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// Integer handle of a vertex. Handles of deleted vertices are reused.
using VertexId = std::int32_t;
/// Integer handle of a tetrahedron. Handles of deleted tets are reused.
using TetId = std::int32_t;

/// The "no element" handle.
inline constexpr std::int32_t kNone = -1;

/// Four vertex ids of a tet, positively oriented: orient3d(v0,v1,v2,v3) > 0,
/// i.e. (v1-v0)x(v2-v0).(v3-v0) > 0 (CGAL/TetGen convention).
using TetVertices = std::array<VertexId, 4>;

/// Local face f of a tet is opposite local vertex f; its vertices in this order
/// give the outward normal (right-hand rule).
inline constexpr int kFaceVertex[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

/// The six local edges of a tet, as pairs of local vertex indices.
inline constexpr int kEdgeVertex[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

}  // namespace remesh

#pragma once
// Bitwise equality of mesh values (internal header): what "bit-identical"
// means for rollback checks (TetMesh::bit_identical) and for MeshPatch's
// before-state test — NaN equals itself, -0 differs from +0.
#include <remesh/tet_mesh.hpp>

#include <cstring>

namespace remesh::bitwise {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

inline bool same_bits(const Vec3& a, const Vec3& b) {
    return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

inline bool same_data(const VertexData& a, const VertexData& b) {
    bool eq = a.kind == b.kind && a.fixed == b.fixed && a.marker == b.marker && same_bits(a.dir, b.dir) &&
              same_bits(a.home, b.home) && same_bits(a.quadric.b, b.quadric.b) && same_bits(a.quadric.c, b.quadric.c);
    for (int i = 0; i < 9 && eq; ++i) eq = same_bits(a.quadric.A.data()[i], b.quadric.A.data()[i]);
    return eq;
}

}  // namespace remesh::bitwise

#include "field_checks.hpp"

#include "fuzz_support.hpp"

#include <remesh/mesh_generators.hpp>

#include <cmath>
#include <vector>

namespace remesh::fuzz {

namespace {

/// Vertices, edge midpoints and barycenters of the tets.
std::vector<Vec3> probe_points(const MeshData& mesh) {
    std::vector<Vec3> points = mesh.points;
    for (const TetVertices& t : mesh.tets) {
        Vec3 sum = Vec3::Zero();
        for (int a = 0; a < 4; ++a) {
            sum += mesh.points[t[a]];
            for (int b = a + 1; b < 4; ++b) points.push_back(0.5 * (mesh.points[t[a]] + mesh.points[t[b]]));
        }
        points.push_back(0.25 * sum);
    }
    return points;
}

std::string where(const Vec3& x) {
    return "(" + std::to_string(x.x()) + ", " + std::to_string(x.y()) + ", " + std::to_string(x.z()) + ")";
}

}  // namespace

const MeshData& probe_mesh() {
    static const MeshData mesh = box_mesh({1, 1, 1});
    return mesh;
}

void check_size_field(const SizeField& field, const MeshData& mesh) {
    if (!field) finding("an accepted size spec gave an empty field");
    for (const Vec3& x : probe_points(mesh)) {
        const double l = field(x);
        if (!(std::isfinite(l) && l > 0)) finding("size field '" + field.description() + "' is " + std::to_string(l) + " at " + where(x));
    }
}

void check_tensor_field(const TensorField& field, const MeshData& mesh) {
    if (!field) finding("an accepted tensor spec gave an empty field");
    for (const Vec3& x : probe_points(mesh)) {
        const std::string why = tensor_problem(field(x));
        if (!why.empty()) finding("tensor field '" + field.description() + "' is " + why + " at " + where(x));
    }
}

}  // namespace remesh::fuzz

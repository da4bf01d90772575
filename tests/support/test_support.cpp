#include "support/test_support.hpp"

#include <remesh/mesh_generators.hpp>

#include <remesh/predicates.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

namespace remesh::test {

std::string data_path(const std::string& name) { return std::string(REMESH_TEST_DATA_DIR) + "/" + name; }
std::string shared_mesh_path(const std::string& name) { return std::string(REMESH_SHARED_MESH_DIR) + "/" + name; }
bool have_shared_meshes() { return std::filesystem::is_directory(REMESH_SHARED_MESH_DIR); }
std::vector<std::string> small_corpus() { return {"cube1k", "rand1", "octopus", "knight_delaunay", "lshape_delaunay"}; }

double mesh_volume(const TetMesh& m) {
    double v = 0;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) v += m.volume(t);
    return v;
}

std::vector<TetId> alive_tets(const TetMesh& m) {
    std::vector<TetId> k;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) k.push_back(t);
    return k;
}

MeshData kuhn_cube(int n) { return box_mesh({n, n, n}); }

MeshData jittered_kuhn_cube(int n, unsigned seed) {
    MeshData d = kuhn_cube(n);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-0.15 / n, 0.15 / n);
    for (Vec3& p : d.points) {
        const bool boundary = (p.array() == 0.0).any() || (p.array() == 1.0).any();
        if (!boundary) p += Vec3(u(rng), u(rng), u(rng));
    }
    return d;
}

MeshData kuhn_bar(int n) {
    MeshData d = kuhn_cube(n);
    for (Vec3& p : d.points) p.x() *= 3.0;
    return d;
}

Vec3 twisted_bar_point(const Vec3& rest, double degrees, double x_fixed) {
    const double w = std::clamp((rest.x() - x_fixed) / (3.0 - x_fixed), 0.0, 1.0);
    const Eigen::AngleAxisd R(w * degrees * M_PI / 180.0, Vec3::UnitX());
    const Vec3 c(rest.x(), 0.5, 0.5);
    return c + R * (rest - c);
}

}  // namespace remesh::test

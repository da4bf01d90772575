#include "support/test_support.hpp"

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

MeshData kuhn_cube(int n) {
    MeshData d;
    auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) d.points.emplace_back(double(i) / n, double(j) / n, double(k) / n);
    // Kuhn: the 6 paths from corner 000 to 111 through the cube's vertices.
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const auto& p : perms) {
                    int c[3] = {i, j, k};
                    TetVertices t;
                    t[0] = id(c[0], c[1], c[2]);
                    for (int s = 0; s < 3; ++s) {
                        c[p[s]] += 1;
                        t[s + 1] = id(c[0], c[1], c[2]);
                    }
                    const auto& P = d.points;
                    if (orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) < 0) std::swap(t[0], t[1]);
                    d.tets.push_back(t);
                }
    return d;
}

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

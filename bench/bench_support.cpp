#include "bench_support.hpp"

#include <remesh/predicates.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

namespace remesh::bench {

MeshData jittered_cube(int n, double jitter) {
    MeshData d;
    auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    const double h = 1.0 / n;
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) {
                Vec3 p(i * h, j * h, k * h);
                const bool interior = i > 0 && j > 0 && k > 0 && i < n && j < n && k < n;
                if (interior) p += h * Vec3(u(rng), u(rng), u(rng));
                d.points.push_back(p);
            }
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
                    if (orient3d(d.points[t[0]], d.points[t[1]], d.points[t[2]], d.points[t[3]]) < 0)
                        std::swap(t[0], t[1]);
                    d.tets.push_back(t);
                }
    return d;
}

std::string shared_mesh(const std::string& name) {
    const std::string p = std::string(REMESH_SHARED_MESH_DIR) + "/" + name;
    return std::filesystem::exists(p + ".node") ? p : std::string();
}

std::string load_average() {
    std::ifstream f("/proc/loadavg");
    std::string a, b, c;
    f >> a >> b >> c;
    return a + " " + b + " " + c;
}

const char* option_value(int argc, char** argv, int& i) {
    if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[i]);
        std::exit(2);
    }
    return argv[++i];
}

}  // namespace remesh::bench

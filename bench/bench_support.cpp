#include "bench_support.hpp"

#include <remesh/mesh_generators.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

namespace remesh::bench {

MeshData jittered_cube(int n, double jitter) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    const double h = 1.0 / n;
    // kuhn_grid_mesh places the points in (k, j, i) order: the jitter draws
    // follow the same sequence for every n.
    return kuhn_grid_mesh({n, n, n}, [&](int i, int j, int k) {
        Vec3 p(i * h, j * h, k * h);
        const bool interior = i > 0 && j > 0 && k > 0 && i < n && j < n && k < n;
        if (interior) p += h * Vec3(u(rng), u(rng), u(rng));
        return p;
    });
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

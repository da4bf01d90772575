#include <remesh/mesh_generators.hpp>

#include <remesh/error.hpp>
#include <remesh/predicates.hpp>

#include <string>
#include <utility>

namespace remesh {

MeshData kuhn_grid_mesh(const std::array<int, 3>& cells, const std::function<Vec3(int, int, int)>& position) {
    const int nx = cells[0], ny = cells[1], nz = cells[2];
    if (nx < 1 || ny < 1 || nz < 1)
        throw OptionError("kuhn_grid_mesh: every cell count must be >= 1, got " + std::to_string(nx) + " x " +
                          std::to_string(ny) + " x " + std::to_string(nz));
    MeshData d;
    auto id = [&](int i, int j, int k) { return static_cast<VertexId>((k * (ny + 1) + j) * (nx + 1) + i); };
    d.points.reserve(static_cast<size_t>(nx + 1) * (ny + 1) * (nz + 1));
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) d.points.push_back(position(i, j, k));
    // Kuhn: the 6 monotone paths from corner 000 to 111 of the cell.
    const int paths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    d.tets.reserve(static_cast<size_t>(6) * nx * ny * nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i)
                for (const auto& path : paths) {
                    int c[3] = {i, j, k};
                    TetVertices t;
                    t[0] = id(c[0], c[1], c[2]);
                    for (int s = 0; s < 3; ++s) {
                        c[path[s]] += 1;
                        t[s + 1] = id(c[0], c[1], c[2]);
                    }
                    const auto& P = d.points;
                    const int o = orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]);
                    if (o == 0)
                        throw InvalidMeshError("kuhn_grid_mesh: a tet of cell (" + std::to_string(i) + ", " +
                                               std::to_string(j) + ", " + std::to_string(k) +
                                               ") is degenerate at the given positions");
                    if (o < 0) std::swap(t[0], t[1]);
                    d.tets.push_back(t);
                }
    return d;
}

MeshData box_mesh(const std::array<int, 3>& cells, const Vec3& lo, const Vec3& hi) {
    if (!((hi - lo).array() > 0.0).all()) throw OptionError("box_mesh: need lo < hi in every coordinate");
    const Vec3 ext = hi - lo;
    return kuhn_grid_mesh(cells, [&](int i, int j, int k) {
        return Vec3(lo.x() + ext.x() * i / cells[0], lo.y() + ext.y() * j / cells[1], lo.z() + ext.z() * k / cells[2]);
    });
}

}  // namespace remesh

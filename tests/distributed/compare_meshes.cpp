// remesh_distributed_compare INPUT SINGLE OUTPUT: checks a gathered output of
// remesh-mpi against its input and the single-process run (tests/distributed):
// consistency (check_mesh), exact boundary (every boundary vertex on the
// input's boundary faces, exactly coplanar; same volume and boundary area to
// 1e-12), no duplicate or unused vertex, dihedral range within 1° of the
// single-process output's. Prints one line per failure; exit 1 if any.
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/predicates.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <vector>

using namespace remesh;

namespace {

int failures = 0;

void fail(const std::string& what) {
    std::cout << "FAIL: " << what << "\n";
    ++failures;
}

std::vector<std::array<Vec3, 3>> boundary_faces(const TetMesh& m) {
    std::vector<std::array<Vec3, 3>> out;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t))
            for (int f = 0; f < 4; ++f)
                if (m.is_boundary_face(t, f)) {
                    const auto v = m.face_vertices(t, f);
                    out.push_back({m.point(v[0]), m.point(v[1]), m.point(v[2])});
                }
    return out;
}

double area(const std::vector<std::array<Vec3, 3>>& faces) {
    double a = 0;
    for (const auto& f : faces) a += 0.5 * (f[1] - f[0]).cross(f[2] - f[0]).norm();
    return a;
}

double volume(const TetMesh& m) {
    double v = 0;
    for (TetId t = 0; t < m.tet_capacity(); ++t)
        if (m.tet_alive(t)) v += m.volume(t);
    return v;
}

// Distance from p to triangle f if p projects into it (up to rounding), else infinity.
double distance_to_face(const std::array<Vec3, 3>& f, const Vec3& p) {
    const Vec3 n = (f[1] - f[0]).cross(f[2] - f[0]);
    const double tol = -1e-9 * n.squaredNorm();
    for (int i = 0; i < 3; ++i)
        if ((f[(i + 1) % 3] - f[i]).cross(p - f[i]).dot(n) < tol) return INFINITY;
    return std::abs(n.normalized().dot(p - f[0]));
}

void check_boundary(const TetMesh& in, const TetMesh& out) {
    const auto faces = boundary_faces(in);
    // Input boundary faces by grid cell of their bounding boxes.
    Vec3 lo = faces.front()[0], hi = lo;
    for (const auto& f : faces)
        for (const Vec3& p : f) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    const int n = 32;
    const Vec3 size = (hi - lo) / n + Vec3::Constant(1e-300);
    auto cell = [&](const Vec3& p, int k) {
        return std::clamp(static_cast<int>(std::floor((p[k] - lo[k]) / size[k])), 0, n - 1);
    };
    std::map<std::array<int, 3>, std::vector<int>> grid;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        Vec3 a = faces[i][0].cwiseMin(faces[i][1]).cwiseMin(faces[i][2]);
        Vec3 b = faces[i][0].cwiseMax(faces[i][1]).cwiseMax(faces[i][2]);
        for (int x = cell(a, 0); x <= cell(b, 0); ++x)
            for (int y = cell(a, 1); y <= cell(b, 1); ++y)
                for (int z = cell(a, 2); z <= cell(b, 2); ++z) grid[{x, y, z}].push_back(static_cast<int>(i));
    }
    long off = 0;
    double worst = 0;
    const double allowed = 1e-12 * (hi - lo).norm();
    for (VertexId v = 0; v < out.vertex_capacity(); ++v) {
        if (!out.vertex_alive(v) || !out.is_boundary_vertex(v)) continue;
        const Vec3& p = out.point(v);
        double d = INFINITY;
        for (int i : grid[{cell(p, 0), cell(p, 1), cell(p, 2)}]) d = std::min(d, distance_to_face(faces[static_cast<std::size_t>(i)], p));
        worst = std::max(worst, d);
        off += !(d <= allowed);
    }
    if (off)
        fail(std::to_string(off) + " boundary vertices farther than 1e-12 of the diagonal from the input boundary "
             "(farthest " + std::to_string(worst) + ")");
    const double a_in = area(faces), a_out = area(boundary_faces(out));
    if (std::abs(a_in - a_out) > 1e-12 * a_in) fail("boundary area " + std::to_string(a_out) + " != " + std::to_string(a_in));
}

void check_vertices(const MeshData& d) {
    std::vector<std::array<double, 3>> p;
    for (const Vec3& x : d.points) p.push_back({x.x(), x.y(), x.z()});
    std::sort(p.begin(), p.end());
    if (std::adjacent_find(p.begin(), p.end()) != p.end()) fail("two vertices at the same position");
    std::vector<char> used(d.points.size(), 0);
    for (const TetVertices& t : d.tets)
        for (VertexId v : t) used[static_cast<std::size_t>(v)] = 1;
    if (std::count(used.begin(), used.end(), 0)) fail("a vertex in no tet");
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::cerr << "usage: remesh_distributed_compare INPUT SINGLE OUTPUT\n";
        return 2;
    }
    try {
        const TetMesh in = load_mesh(argv[1]), single = load_mesh(argv[2]);
        const MeshData out_data = read_mesh(argv[3]);
        const TetMesh out = TetMesh::from_data(out_data);
        const CheckReport report = check_mesh(out);
        if (!report.ok()) fail("check_mesh: " + report.problems.front());
        const double v_in = volume(in), v_out = volume(out);
        if (std::abs(v_in - v_out) > 1e-12 * std::abs(v_in)) fail("volume " + std::to_string(v_out) + " != " + std::to_string(v_in));
        check_boundary(in, out);
        check_vertices(out_data);
        const QualitySummary qs = summarize_quality(single), qo = summarize_quality(out);
        if (qo.inverted) fail(std::to_string(qo.inverted) + " inverted tets");
        if (qo.min_dihedral_deg < qs.min_dihedral_deg - 1.0 || qo.max_dihedral_deg > qs.max_dihedral_deg + 1.0)
            fail("dihedral range " + std::to_string(qo.min_dihedral_deg) + "-" + std::to_string(qo.max_dihedral_deg) +
                 " not within 1 deg of the single process's " + std::to_string(qs.min_dihedral_deg) + "-" +
                 std::to_string(qs.max_dihedral_deg));
        std::printf("%s: %ld tets, %.2f-%.2f deg (single process %.2f-%.2f), volume %.17g\n", argv[3], qo.tets,
                    qo.min_dihedral_deg, qo.max_dihedral_deg, qs.min_dihedral_deg, qs.max_dihedral_deg, v_out);
    } catch (const std::exception& e) {
        fail(e.what());
    }
    return failures ? 1 : 0;
}

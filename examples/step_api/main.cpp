// step_api: the dynamic step API of libremesh (remesh/dynamic.hpp) driven by a
// prescribed twist, as a simulator would drive it.
//
// A box [-0.5,0.5]² × [0,1] of 6×6×6 cubes (6 tets each) is twisted about the
// z axis: bottom face held, top face turned by `twist` degrees in `steps`
// equal steps. The bottom and top vertices are the prescribed motion (fixed
// vertices); everything else follows the twist of its rest position. Each
// step the mesher repairs the tets that left the dihedral bounds, and the
// example carries three fields to the new mesh with the transfer maps:
//   - a per-tet scalar f (initially the tet index parity, 0/1),
//   - a per-vertex velocity (displacement of the step / dt),
//   - the per-vertex rest position (it defines where a new vertex goes next).
//
//   step_api [steps=20] [twist_degrees=180] [min_dihedral=10 max_dihedral=170]
//
// The bounds default to DynamicOptions' 10-170 degrees. The box's side faces
// do not stay flat under the twist, so with constrained boundaries (see run())
// their vertices become corners and cannot move: the tets along the side
// edges at the held bottom and top faces can only be repaired topologically.
// Up to a 180-degree twist they stay within 10-170 degrees; larger twists or
// tighter bounds end steps with bounds_not_met, and eventually the given
// positions invert those tets (inverted_input, which counts as a failure).
//
// Exit code 0 if every step ends without inverted tets and conserves the
// integral Σ_j V_j f_j of the per-tet field to 1e-9 (relative); 1 otherwise;
// 2 on a library error (remesh::Error) or a bad command line; 3 on any other
// exception.
#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_generators.hpp>
#include <remesh/quality.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace {

constexpr int kCells = 6;        // cubes per side
constexpr double kHeight = 1.0;  // box height (z from 0 to kHeight)
constexpr double kPi = 3.14159265358979323846;

// The box as 6·kCells³ tets: each cube split into the six tets along its
// main diagonal (Kuhn subdivision, conforming between neighbouring cubes).
remesh::MeshData make_box() {
    return remesh::box_mesh({kCells, kCells, kCells}, remesh::Vec3(-0.5, -0.5, 0.0), remesh::Vec3(0.5, 0.5, kHeight));
}

// Position at time fraction t in [0, 1] of the material point at rest position X.
remesh::Vec3 twisted(const remesh::Vec3& X, double t, double twist_rad) {
    const double a = twist_rad * t * X.z() / kHeight;
    const double c = std::cos(a), s = std::sin(a);
    return {c * X.x() - s * X.y(), s * X.x() + c * X.y(), X.z()};
}

double tet_volume(const std::vector<remesh::Vec3>& x, const remesh::TetVertices& t) {
    return remesh::signed_volume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]);
}

struct Integrals {
    double field = 0.0;          // Σ_j V_j f_j
    double volume = 0.0;         // Σ_j V_j
    double min_volume = INFINITY;
};

Integrals integrate(const std::vector<remesh::Vec3>& x, const std::vector<remesh::TetVertices>& tets,
                    const std::vector<double>& f) {
    Integrals r;
    for (std::size_t j = 0; j < tets.size(); ++j) {
        const double v = tet_volume(x, tets[j]);
        r.field += v * f[j];
        r.volume += v;
        r.min_volume = std::min(r.min_volume, v);
    }
    return r;
}

int run(int steps, double twist_deg, double min_dihedral, double max_dihedral) {
    remesh::DynamicOptions options;
    // Constrained boundary smoothing keeps the domain (flat facets and straight
    // ridges slide in themselves), so the tet transfer map conserves Σ V f
    // exactly. Under the default quadric smoothing the boundary moves and the
    // map renormalizes its rows, so the integral follows the domain volume.
    options.boundary.mode = remesh::BoundaryMode::constrained;
    options.min_dihedral = min_dihedral;
    options.max_dihedral = max_dihedral;

    remesh::DynamicMesher mesher(make_box(), options);

    // From here on everything is in the mesher's numbering (mesher.mesh()).
    remesh::MeshData current = mesher.mesh();
    const std::size_t nv = current.points.size();
    std::vector<remesh::Vec3> rest = current.points;
    std::vector<std::uint8_t> fixed(nv, 0);
    for (std::size_t i = 0; i < nv; ++i)
        fixed[i] = (rest[i].z() == 0.0 || rest[i].z() == kHeight) ? 1 : 0;
    mesher.set_fixed(fixed);

    std::vector<double> f(current.tets.size());
    for (std::size_t j = 0; j < f.size(); ++j) f[j] = double(j % 2);
    std::vector<remesh::Vec3> velocity(nv, remesh::Vec3::Zero());

    const double twist_rad = twist_deg * kPi / 180.0;
    const double dt = 1.0 / steps;
    int failures = 0;
    std::printf("%4s %-15s %6s %6s %4s %4s %8s %8s %9s %9s %10s %10s %8s %7s\n", "step", "status", "tets", "verts",
                "bad", "aft", "min_dih", "max_dih", "remeshed", "cumul", "int_relerr", "vol_relerr", "max|v|", "sec");
    for (int s = 1; s <= steps; ++s) {
        // The simulator's part: new positions (current numbering) and the
        // velocity over the step.
        std::vector<remesh::Vec3> positions(current.points.size());
        std::vector<remesh::Vec3> step_velocity(current.points.size());
        for (std::size_t i = 0; i < positions.size(); ++i) {
            positions[i] = twisted(rest[i], s * dt, twist_rad);
            step_velocity[i] = (positions[i] - current.points[i]) / dt;
        }
        // Σ V f of the old tets at the new positions: what the transfer must keep.
        const Integrals before = integrate(positions, current.tets, f);

        remesh::StepResult r = mesher.step(positions);

        f = remesh::transfer_tet_field(r.transfer, f, 1);
        velocity = remesh::transfer_vertex_field(r.transfer, step_velocity);
        rest = remesh::transfer_vertex_field(r.transfer, rest);

        bool ok = f.size() == r.mesh.tets.size() && velocity.size() == r.mesh.points.size() &&
                  rest.size() == r.mesh.points.size();
        if (!ok) {
            std::printf("step %d: transferred field sizes do not match the new mesh\n", s);
            return 1;
        }
        const Integrals after = integrate(r.mesh.points, r.mesh.tets, f);
        const double relerr = std::abs(after.field - before.field) / std::max(std::abs(before.field), 1e-300);
        // Diagnostic: did the repair keep the domain? (It should, with constrained boundaries.)
        const double volerr = std::abs(after.volume - before.volume) / before.volume;
        double vmax = 0.0;
        for (const auto& v : velocity) vmax = std::max(vmax, v.norm());

        const remesh::StepStats& st = r.stats;
        std::printf("%4ld %-15s %6ld %6ld %4ld %4ld %8.3f %8.3f %8.4f%% %8.4f%% %10.2e %10.2e %8.4f %7.3f\n",
                    st.step, remesh::step_status_name(r.status), st.tets, st.vertices, st.bad_tets_before,
                    st.bad_tets_after, st.min_dihedral, st.max_dihedral, 100.0 * st.remeshed_volume,
                    100.0 * st.cumulative_remeshed_volume, relerr, volerr, vmax, st.seconds);
        std::fflush(stdout);  // one line per step, also when a later step fails

        if (r.status == remesh::StepStatus::inverted_input || st.inverted_after > 0 || after.min_volume <= 0.0) {
            std::printf("step %d: inverted tets (%ld before, %ld after repair, smallest volume %.3g)\n", s,
                        st.inverted_before, st.inverted_after, after.min_volume);
            ++failures;
        }
        if (!(relerr <= 1e-9)) {
            std::printf("step %d: sum V f not conserved: %.17g -> %.17g (relative %.3g; domain volume %.17g -> "
                        "%.17g)\n", s, before.field, after.field, relerr, before.volume, after.volume);
            ++failures;
        }
        current = std::move(r.mesh);
    }
    std::printf("cumulative remeshed volume: %.4f%% (topological only: %.4f%%)\n",
                100.0 * mesher.cumulative_remeshed_volume(true), 100.0 * mesher.cumulative_remeshed_volume(false));
    std::printf("%s\n", failures == 0 ? "ok" : "FAILED");
    return failures == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    int steps = 20;
    double twist_deg = 180.0;
    double min_dih = remesh::DynamicOptions{}.min_dihedral, max_dih = remesh::DynamicOptions{}.max_dihedral;
    if (argc > 5 || argc == 4) {
        std::fprintf(stderr, "usage: %s [steps] [twist_degrees] [min_dihedral max_dihedral]\n", argv[0]);
        return 2;
    }
    if (argc > 1) steps = std::atoi(argv[1]);
    if (argc > 2) twist_deg = std::atof(argv[2]);
    if (argc > 4) min_dih = std::atof(argv[3]), max_dih = std::atof(argv[4]);
    if (steps < 1 || !std::isfinite(twist_deg)) {
        std::fprintf(stderr, "%s: steps must be >= 1 and the twist finite\n", argv[0]);
        return 2;
    }
    try {
        return run(steps, twist_deg, min_dih, max_dih);
    } catch (const remesh::Error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {  // not an API error: a bug
        std::fprintf(stderr, "internal error: %s\n", e.what());
        return 3;
    }
}

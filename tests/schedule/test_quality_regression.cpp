// Absolute quality of the static schedule with default options on small
// meshes: the figures of docs/performance.md ("Static improvement") minus a
// small margin. A relative test ("better than the input") would still pass
// after a large regression of the schedule; this one does not.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <string>

using namespace remesh;

namespace {

struct Expected {
    const char* mesh;
    double min_dihedral, max_dihedral;  // degrees, as measured with the defaults
};

// The schedule is deterministic (any thread count), so the margin only
// leaves room for deliberate small trade-offs, not for noise.
constexpr double kMarginDeg = 0.75;

}  // namespace

TEST_CASE("the static schedule reaches its measured quality on small meshes", "[schedule][improve][regression]") {
    const Expected expected[] = {
        {"cube1k", 41.51, 108.77},
        {"rand1", 41.30, 109.47},
        {"lshape_delaunay", 40.55, 111.77},
        {"knight_delaunay", 10.68, 154.06},
        {"octopus", 11.36, 161.27},
    };
    for (const Expected& e : expected) {
        INFO(e.mesh);
        TetMesh m = load_mesh(test::data_path(std::string(e.mesh) + ".node"));
        const ImproveResult r = improve_mesh(m, ImproveOptions{});
        CHECK(r.after.inverted == 0);
        CHECK(check_mesh(m).ok());
        CHECK(r.after.min_dihedral_deg >= e.min_dihedral - kMarginDeg);
        CHECK(r.after.max_dihedral_deg <= e.max_dihedral + kMarginDeg);
    }
}

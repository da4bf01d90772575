// Vertex colouring for independent-set smoothing: valid (no tet has
// two vertices of one colour), complete, deterministic across thread counts,
// and the colour classes partition the vertices in ascending order.
#include <catch2/catch.hpp>

#include "core/vertex_coloring.hpp"
#include "support/test_support.hpp"

#include <remesh/mesh_io.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <set>

using namespace remesh;

namespace {

/// Largest number of edge neighbours of a vertex (greedy colourings use at most this + 1 colours).
int max_degree(const TetMesh& m) {
    int d = 0;
    std::vector<VertexId> nb;
    for (VertexId v = 0; v < m.vertex_capacity(); ++v)
        if (m.vertex_alive(v) && m.vertex_tet(v) != kNone) {
            m.vertex_neighbors(v, nb);
            d = std::max(d, static_cast<int>(nb.size()));
        }
    return d;
}

void check_coloring(const TetMesh& m) {
    const VertexColoring c = color_vertices(m, 1);
    CHECK(is_valid_coloring(m, c.color));
    CHECK(c.colors >= 4);  // a tet needs four colours
    CHECK(c.colors <= max_degree(m) + 1);
    // Classes: every coloured vertex exactly once, ascending within a class, of its colour.
    long coloured = 0;
    for (int col : c.color) coloured += col >= 0;
    REQUIRE(static_cast<long>(c.members.size()) == coloured);
    REQUIRE(static_cast<int>(c.offset.size()) == c.colors + 1);
    for (int k = 0; k < c.colors; ++k) {
        CHECK(c.offset[k + 1] > c.offset[k]);  // no empty class
        for (long i = c.offset[k]; i < c.offset[k + 1]; ++i) {
            CHECK(c.color[c.members[i]] == k);
            if (i > c.offset[k]) CHECK(c.members[i - 1] < c.members[i]);
        }
    }
    for (int threads : {2, 3}) {
        const VertexColoring p = color_vertices(m, threads);
        CHECK(p.color == c.color);
        CHECK(p.members == c.members);
        CHECK(p.rounds == c.rounds);
    }
}

}  // namespace

TEST_CASE("vertex colouring of a Kuhn cube is valid and thread-independent", "[core][coloring]") {
    const TetMesh m = TetMesh::from_data(test::kuhn_cube(12));
    check_coloring(m);
}

TEST_CASE("vertex colouring of the corpus meshes", "[core][coloring]") {
    for (const std::string& name : test::small_corpus()) {
        INFO(name);
        check_coloring(load_mesh(test::data_path(name + ".node")));
    }
}

TEST_CASE("vertex colouring leaves isolated vertices uncoloured; a clash is detected", "[core][coloring]") {
    MeshData d = test::kuhn_cube(3);
    d.points.push_back(Vec3(5, 5, 5));  // used by no tet
    const TetMesh m = TetMesh::from_data(d);
    const VertexColoring c = color_vertices(m, 2);
    CHECK(c.color.back() == -1);
    CHECK(is_valid_coloring(m, c.color));
    std::vector<int> clash = c.color;
    const TetVertices& t0 = m.tet(0);
    clash[t0[1]] = clash[t0[0]];
    CHECK_FALSE(is_valid_coloring(m, clash));
}

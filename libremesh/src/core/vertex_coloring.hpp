#pragma once
// Vertex colouring for independent-set smoothing (design in
// docs/parallel.md). Two vertices of one colour never share a tet, so
// smoothing every vertex of one colour changes disjoint sets of tets: the
// moves of a colour class can run in parallel, and their result does not
// depend on the order within the class.
//
// The colouring is Jones-Plassmann with fixed pseudo-random priorities (a
// hash of the handle): in each round every uncoloured vertex whose priority
// beats all its uncoloured neighbours takes the smallest colour none of its
// neighbours has. Each round reads only the previous rounds' colours, so the
// result depends on the mesh alone, never on the thread count or schedule.
// Prototype: not used by the passes yet.
#include <remesh/tet_mesh.hpp>

#include <vector>

namespace remesh {

struct VertexColoring {
    /// Colour of each vertex handle (size vertex_capacity()); -1 for dead
    /// vertices and vertices of no alive tet.
    std::vector<int> color;
    int colors = 0;  ///< number of colours used
    int rounds = 0;  ///< Jones-Plassmann rounds
    /// The vertices of colour c, ascending: members[offset[c] .. offset[c+1]).
    std::vector<VertexId> members;
    std::vector<long> offset;
};

/// Colours the vertices of the alive tets so that no tet has two vertices of
/// one colour (equivalently: no edge joins two vertices of one colour).
/// @param threads parallel.hpp convention (0 = OpenMP's default); the
///        colouring is the same for every value.
VertexColoring color_vertices(const TetMesh& mesh, int threads = 0);

/// True if no alive tet has two vertices of one colour and every vertex of an
/// alive tet has a colour >= 0.
bool is_valid_coloring(const TetMesh& mesh, const std::vector<int>& color);

}  // namespace remesh

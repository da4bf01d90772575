#pragma once
// The single threshold of the dynamic schedule (§8.2.4): a tet is bad if one
// of its dihedral angles leaves [min, max] (or, if a quality bound is given,
// its quality is below it), or if it is not positively oriented.
#include "ops/operation.hpp"

#include <remesh/tet_mesh.hpp>

#include <array>
#include <vector>

namespace remesh {

struct QualityBound {
    double min_angle = 0.0;   ///< radians
    double max_angle = M_PI;  ///< radians
    double min_quality = 0.0; ///< if > 0, used instead of the angles
    QualityOptions quality{};

    bool bad(const TetMesh& mesh, TetId t) const;
    /// The same test on corner positions that are not (yet) the mesh's.
    bool bad(const std::array<Vec3, 4>& p) const;
    /// Alive bad tets of `tets`, worst quality first (ties by handle).
    std::vector<TetId> bad_tets(const TetMesh& mesh, const std::vector<TetId>& tets) const;
    bool all_good(const TetMesh& mesh, const std::vector<TetId>& tets) const;

private:
    bool bad_shape(const std::array<Vec3, 4>& p) const;  ///< angles or quality only
};

}  // namespace remesh

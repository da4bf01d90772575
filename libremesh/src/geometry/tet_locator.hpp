#pragma once
// Point location in a set of tets (internal header).
//
// The dynamic mesher's vertex transfer map interpolates old per-vertex fields
// at the vertices of a remeshed region: each new vertex is located among the
// region's old tets and gets their barycentric weights. The set is a few
// hundred to ~100k tets, queried many times, so the tets are binned once in a
// uniform grid whose cell is about the mean tet size.
#include <remesh/types.hpp>

#include <array>
#include <utility>
#include <vector>

namespace remesh {

/// Point of the (closed) tet t nearest to p; p itself if p is in t. Works for
/// degenerate tets too (their hull is the union of their faces).
Vec3 closest_point_in_tet(const std::array<Vec3, 4>& t, const Vec3& p);

/// Euclidean distance from p to the closed tet t (0 inside).
double point_tet_distance(const std::array<Vec3, 4>& t, const Vec3& p);

/// A uniform-grid spatial index over tets given with caller ids. Immutable
/// after construction; all queries are const, deterministic and thread-safe.
class TetLocator {
public:
    using Entry = std::pair<int, std::array<Vec3, 4>>;

    /// Barycentric weights of p at or below this count as inside.
    static constexpr double kInsideTolerance = 1e-12;

    /// Result of locate().
    struct Location {
        int id = -1;                    ///< the chosen tet's id, -1 only if the locator is empty
        std::array<double, 4> weights{};  ///< in [0, 1], summing to 1, for the tet's vertices in input order
        bool inside = false;            ///< all barycentric coordinates >= -kInsideTolerance
        double distance = 0.0;          ///< distance from p to the tet (0, or rounding-small, when inside)
    };

    /// Tets of either orientation; ids must be distinct (any order, any
    /// values). Exactly degenerate tets are indexed for candidates() but
    /// never returned by locate().
    /// @throws std::invalid_argument on duplicate ids or non-finite coordinates.
    explicit TetLocator(const std::vector<Entry>& tets);

    int size() const { return static_cast<int>(ids_.size()); }
    bool empty() const { return ids_.empty(); }

    /// Replaces `out` by the ids of the tets whose bounding box meets the
    /// closed box [lo, hi], ascending and without duplicates.
    void candidates(const Vec3& lo, const Vec3& hi, std::vector<int>& out) const;

    /// @brief A tet containing p, else the nearest tet.
    ///
    /// Containing: all barycentric coordinates >= -kInsideTolerance. Among
    /// several containing tets (p on a shared face, edge or vertex) the one
    /// whose smallest barycentric coordinate is largest wins, i.e. the tet p
    /// is most inside; ties go to the smaller id. If no tet contains p, the
    /// nearest one by Euclidean distance (ties: smaller id) is returned with
    /// inside = false; the search grows ring by ring from p's grid cell
    /// until no unvisited cell can hold a nearer tet, so it never fails on
    /// a locator with a non-degenerate tet. Weights are the barycentric
    /// coordinates clamped to [0, 1] and renormalized to sum 1. Returns id -1
    /// only if there is no non-degenerate tet.
    /// @throws std::invalid_argument if p is not finite.
    Location locate(const Vec3& p) const;

private:
    struct Box {
        Vec3 lo, hi;
    };

    std::array<int, 3> cell_of(const Vec3& p) const;
    int cell_index(int i, int j, int k) const { return (k * dims_[1] + j) * dims_[0] + i; }
    double box_distance(const Box& box, const Vec3& p) const;
    Box cell_box(int i, int j, int k) const;
    bool find_containing(const Vec3& p, Location& loc) const;
    int find_nearest(const Vec3& p, double& best_distance) const;
    Location make_location(int index, const Vec3& p, double distance) const;

    // Tets sorted by id; internal index = rank of the id.
    std::vector<int> ids_;
    std::vector<std::array<Vec3, 4>> tets_;
    std::vector<Box> boxes_;
    std::vector<char> degenerate_;
    // The grid: cell c holds items_[cell_start_[c] .. cell_start_[c+1]), ascending.
    Box bounds_{Vec3::Zero(), Vec3::Zero()};
    std::array<int, 3> dims_{1, 1, 1};
    Vec3 cell_size_ = Vec3::Zero();
    Vec3 inv_cell_size_ = Vec3::Zero();
    std::vector<int> cell_start_;
    std::vector<int> items_;
};

}  // namespace remesh

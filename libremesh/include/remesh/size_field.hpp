#pragma once
/// @file size_field.hpp
/// @brief Ideal edge length fields ℓ(x) for size control (reference ch. 6).
///
/// A SizeField is a positive function of position. An edge ab is judged by
/// its normalized length ρ = |b − a| / ℓ((a + b)/2), i.e. ℓ is evaluated at
/// the edge midpoint, and it is acceptable when s ≤ ρ ≤ l (eq. 6.1) for the
/// coefficients s ≤ 1 ≤ l of ImproveOptions (defaults 0.5 and 1.5 for size
/// control; 1.0 and 2.5 for keep_sizes, as in §6.2).
///
/// Per-vertex fields are turned into functions of position by linear
/// (barycentric) interpolation in the tets of the mesh the values belong to
/// (found by a uniform-grid point locator): the field does not depend on
/// which vertices the mesh has later, so inserted and removed vertices need
/// no bookkeeping. A point outside that mesh (quadric boundary smoothing may
/// move the boundary slightly) takes the clamped barycentric value of the
/// nearest tet found around it.
///
/// @code
///   remesh::ImproveOptions o;
///   o.size_field = remesh::SizeField::constant(0.1);                    // uniform
///   o.size_field = remesh::SizeField::linear_ramp(0, 0.0, 1.0, 0.2, 0.05); // graded along x
///   o.size_field = remesh::SizeField::from_function([](const remesh::Vec3& x) { return 0.05 + 0.1 * x.norm(); });
///   o.size_field = remesh::load_size_field("sizes.txt", mesh_data);     // one value per vertex
/// @endcode
///
/// Copies are cheap (shared immutable state) and evaluation is thread-safe
/// as long as a user callback is.

#include <remesh/export.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/tensor_field.hpp>
#include <remesh/tet_mesh.hpp>
#include <remesh/types.hpp>

#include <functional>
#include <string>
#include <vector>

namespace remesh {

class REMESH_API SizeField {
public:
    using Function = std::function<double(const Vec3&)>;

    /// The empty field: no size control.
    SizeField() = default;

    /// ℓ(x) = length everywhere. @throws OptionError unless length is finite and > 0.
    static SizeField constant(double length);

    /// ℓ(x) = f(x) (a C++ callback). f must return a finite positive value at
    /// every point of the domain; where it does not, edges are not limited.
    /// @throws OptionError if f is empty.
    static SizeField from_function(Function f, std::string description = "callback");

    /// Linear ramp along coordinate `axis` (0 = x, 1 = y, 2 = z): ℓ = length_from at
    /// coordinate `from`, length_to at `to`, linear in between and constant beyond.
    /// @throws OptionError on a bad axis, from == to, or a non-positive length.
    static SizeField linear_ramp(int axis, double from, double to, double length_from, double length_to);

    /// Smaller near a point: ℓ = length_near at `center`, growing linearly with
    /// the distance to length_far at distance `radius`, constant beyond.
    /// @throws OptionError on non-positive lengths or radius.
    static SizeField near_point(const Vec3& center, double length_near, double length_far, double radius);

    /// One value per vertex of `mesh` (same numbering), interpolated
    /// barycentrically in its tets (see the file comment).
    /// @throws OptionError if the count differs from mesh.points.size() or a
    ///         value is not finite and positive (naming the vertex).
    static SizeField from_vertex_values(const MeshData& mesh, std::vector<double> values);

    bool empty() const { return !m_f; }
    explicit operator bool() const { return !empty(); }
    /// ℓ(x). Precondition: !empty().
    double operator()(const Vec3& x) const { return m_constant ? m_value : m_f(x); }
    /// ℓ at the midpoint of ab.
    double at_edge(const Vec3& a, const Vec3& b) const { return (*this)(0.5 * (a + b)); }
    bool is_constant() const { return m_constant; }
    /// A short description for logs ("constant 0.1", "ramp x ...", "vertex values (file)").
    const std::string& description() const { return m_description; }
    void set_description(std::string d) { m_description = std::move(d); }

private:
    Function m_f;
    bool m_constant = false;
    double m_value = 0.0;
    std::string m_description;
};

/// Reads one positive value per vertex. A `.vtu` file: the point array
/// `array` (if empty: the only one-component point array, or the one named
/// "size", "sizes", "ideal_edge_length" or "h"). Any other file: plain text,
/// one number per line ('#' starts a comment, blank lines are skipped).
/// @throws IoError naming the file and line (text) or the array (VTU) when the
///         file cannot be read, a line holds no number or more than one, a
///         value is not finite and positive, or the count is not `vertices`.
REMESH_API std::vector<double> read_vertex_sizes(const std::string& path, std::size_t vertices, const std::string& array = {});

/// A per-vertex size field from a file. A `.vtu` file is its own background
/// mesh (its tets and its point array, so it may differ from `mesh`); a text
/// file lists one value per vertex of `mesh`.
/// @throws IoError as read_vertex_sizes or read_mesh.
REMESH_API SizeField load_size_field(const std::string& path, const MeshData& mesh, const std::string& array = {});

/// The command-line syntax of a size field (`remesh improve --size`,
/// `--size-ramp`, `--size-point`; files go through load_size_field):
///   L                          a constant ideal edge length L > 0
///   Fx                         F > 0 times the median edge length of `mesh` (e.g. 2x)
///   ramp:AXIS:L0:L1[:C0:C1]    SizeField::linear_ramp along x|y|z from L0 at
///                              coordinate C0 to L1 at C1 (default: the mesh's extent)
///   point:X,Y,Z:NEAR:FAR:R     SizeField::near_point
/// @throws OptionError naming the spec and the problem.
REMESH_API SizeField parse_size_field(const std::string& spec, const TetMesh& mesh);

/// What parse_size_field checks without a mesh: the form of the spec and
/// its numbers (so that a command can reject it before reading a mesh).
/// @throws OptionError as parse_size_field.
REMESH_API void check_size_spec(const std::string& spec);

/// Edge lengths of a mesh, optionally normalized by a size field.
struct EdgeLengthSummary {
    long edges = 0;
    double min_length = 0.0, median_length = 0.0, max_length = 0.0;
    /// Normalized lengths ρ = length / ℓ(midpoint) (only with a field).
    double min_ratio = 0.0, median_ratio = 0.0, max_ratio = 0.0;
    long too_short = 0;  ///< ρ < shortest
    long too_long = 0;   ///< ρ > longest
    double fraction_in_range = 1.0;  ///< (edges − too_short − too_long) / edges
};

/// Median length of the distinct edges of the alive tets (0 for an empty
/// mesh); in isotropic space (tensor_length) when `tensor` is not empty.
REMESH_API double median_edge_length(const TetMesh& mesh, const TensorField& tensor = {});

/// Lengths of every distinct edge; ratios and range counts when `field` is
/// not empty (edges where ℓ is not finite and positive count as in range).
/// With a `tensor` every length is measured in isotropic space (§7.1).
REMESH_API EdgeLengthSummary summarize_edge_lengths(const TetMesh& mesh, const SizeField& field = {}, double shortest = 0.5,
                                         double longest = 1.5, const TensorField& tensor = {});

}  // namespace remesh

#pragma once
/// @file tensor_field.hpp
/// @brief Scaling-tensor fields E(x) for anisotropic meshing (reference ch. 7).
///
/// E(x) is a 3x3 symmetric positive definite matrix that maps physical space
/// to an "isotropic space" (§7.1, eq. 7.1: E = U diag(S1, S2, S3) Uᵀ stretches
/// space by S_i along the orthonormal directions u_i). With a field set in
/// QualityOptions::tensor:
///   * a tet's quality is the isotropic measure of its image
///     (E v1, E v2, E v3, E v4), E evaluated once, at the tet's barycenter;
///   * an edge's length (size limits, size control) is |E (b − a)|, E at the
///     edge midpoint; the ideal length ℓ is an isotropic-space length;
///   * reported dihedral angles are those of the image (isotropic space).
/// Validity (orientation) is always decided in physical space with exact
/// predicates; E is never trusted for it.
///
/// @code
///   remesh::ImproveOptions o;
///   o.quality.tensor = remesh::TensorField::stretch(0, 3.0);   // E = diag(3, 1, 1), Fig. 7.1b
///   o.quality.tensor = remesh::TensorField::sink();            // Fig. 7.2b
///   o.quality.tensor = remesh::TensorField::from_function(
///       [](const remesh::Vec3& x) { return remesh::Mat3(remesh::Vec3(1 + x.x() * x.x(), 1, 1).asDiagonal()); });
///   o.quality.tensor = remesh::parse_tensor_field("stretch:x:3", mesh_data);  // the CLI's --tensor syntax
/// @endcode
///
/// Copies are cheap (shared immutable state); evaluation is thread-safe as
/// long as a user callback is. The empty field means isotropic (E = I) and
/// costs nothing: the quality code tests it once per call.

#include <remesh/export.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/types.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace remesh {

class REMESH_API TensorField {
public:
    using Function = std::function<Mat3(const Vec3&)>;

    /// The empty field: isotropic (no tensor).
    TensorField() = default;

    /// E(x) = E everywhere. @throws OptionError unless E is finite, symmetric
    /// (to 1e-12 relative) and positive definite.
    static TensorField constant(const Mat3& E);

    /// E = identity with `factor` on the diagonal entry of `axis` (0 = x, 1 =
    /// y, 2 = z): distances along the axis are `factor` times longer in
    /// isotropic space, so tets become `factor` times thinner along it
    /// (Fig. 7.1b: stretch(0, 3) = diag(3, 1, 1)).
    /// @throws OptionError on a bad axis or a factor that is not finite and > 0.
    static TensorField stretch(int axis, double factor);

    /// E(x) = S_c(x) I with S_c = 1 / (|x − center| + 0.5) (Fig. 7.1c):
    /// smaller tets near the center.
    static TensorField scale_center(const Vec3& center = Vec3::Zero());

    /// E(x) = U diag(1, S_s, S_s) Uᵀ with S_s = 1 + sqrt(|x − center|) and
    /// u_1 = the radial direction (Fig. 7.2b, "sink"); E = I at the center.
    static TensorField sink(const Vec3& center = Vec3::Zero());

    /// E(x) = U diag(S_s, 1, 1) Uᵀ, same S_s and radial u_1 (Fig. 7.2c, "swirl").
    static TensorField swirl(const Vec3& center = Vec3::Zero());

    /// A sine-wave field (Fig. 7.3): the wave z = amplitude · sin(2π x / wavelength)
    /// in the x-z plane, E = I + (stretch − 1) u uᵀ where u is the wave's unit
    /// tangent (1, 0, z'(x)) / |.| when `along_wave`, or its unit normal
    /// (−z'(x), 0, 1) / |.| otherwise — distances along u are `stretch` times
    /// longer in isotropic space.
    /// @throws OptionError unless stretch and wavelength are finite and > 0
    ///         and amplitude is finite.
    static TensorField sine(double stretch = 3.0, double amplitude = 0.25, double wavelength = 1.0,
                            bool along_wave = true);

    /// E(x) = f(x) (a C++ callback). f must return a symmetric positive
    /// definite matrix at every point of the domain (not checked per call;
    /// a non-SPD value only misjudges quality — validity never depends on E).
    /// @param constant declare that f does not depend on x (skips the
    ///        finite-difference derivative of E in smoothing gradients).
    /// @throws OptionError if f is empty.
    static TensorField from_function(Function f, std::string description = "callback", bool constant = false);

    /// One tensor per vertex of `mesh` (same numbering), linearly
    /// (barycentrically) interpolated in its tets — a convex combination of
    /// SPD matrices is SPD. A point outside the mesh takes the clamped
    /// barycentric value of the nearest tet.
    /// @throws OptionError if the count differs from mesh.points.size() or a
    ///         value is not SPD (naming the vertex).
    static TensorField from_vertex_values(const MeshData& mesh, std::vector<Mat3> values);

    bool empty() const { return !m_f && !m_constant; }
    explicit operator bool() const { return !empty(); }
    /// E(x). Precondition: !empty().
    Mat3 operator()(const Vec3& x) const { return m_constant ? m_value : m_f(x); }
    /// True if E does not depend on x.
    bool is_constant() const { return m_constant; }
    /// A short description for logs ("stretch x 3", "sink", "vertex values (file)").
    const std::string& description() const { return m_description; }
    void set_description(std::string d) { m_description = std::move(d); }

private:
    Function m_f;
    bool m_constant = false;
    Mat3 m_value = Mat3::Identity();
    std::string m_description;
};

/// Length of segment ab in isotropic space, |E(m)(b − a)| with E at the
/// midpoint m (§7.1); |b − a| for an empty field.
inline double tensor_length(const TensorField& E, const Vec3& a, const Vec3& b) {
    if (!E) return (b - a).norm();
    return (E(0.5 * (a + b)) * (b - a)).norm();
}

/// Empty string if E is finite, symmetric (1e-12 relative) and positive
/// definite; otherwise the reason ("not symmetric", "not positive definite
/// (eigenvalue -1)", ...).
REMESH_API std::string tensor_problem(const Mat3& E);

/// Reads one tensor per vertex. A `.vtu` file: the point array `array` with
/// 6 or 9 components (if `array` is empty: the one named "tensor", "E" or
/// "scaling_tensor", else the only point array with 6 or 9 components). Any
/// other file: plain text, one vertex per line with either 6 numbers
/// XX YY ZZ XY YZ XZ (VTK's symmetric-tensor order) or 9 numbers (row-major),
/// '#' starts a comment, blank lines are skipped.
/// @throws IoError naming the file and line (text) or array and vertex (VTU)
///         on unreadable files, wrong counts, or a value that is not SPD.
REMESH_API std::vector<Mat3> read_vertex_tensors(const std::string& path, std::size_t vertices, const std::string& array = {});

/// A per-vertex tensor field from a file: a `.vtu` file is its own background
/// mesh; a text file lists one tensor per vertex of `mesh`.
/// @throws IoError as read_vertex_tensors or read_mesh.
REMESH_API TensorField load_tensor_field(const std::string& path, const MeshData& mesh, const std::string& array = {});

/// The command-line syntax of a field (`remesh improve/quality --tensor`):
///   stretch:AXIS:S            diag with S on axis x|y|z (stretch:x:3 = diag(3,1,1))
///   scale-center[:X,Y,Z]      Fig. 7.1c about the point (default the origin)
///   sink[:X,Y,Z]              Fig. 7.2b
///   swirl[:X,Y,Z]             Fig. 7.2c
///   sine[:along|normal[:S[:A[:L]]]]  Fig. 7.3 (defaults along, 3, 0.25, 1)
///   matrix:XX,YY,ZZ,XY,YZ,XZ  a constant tensor (or 9 numbers, row-major)
///   FILE                      per-vertex tensors (read_vertex_tensors)
/// @throws OptionError naming the problem for a malformed built-in spec;
///         IoError for an unreadable or malformed file (a spec that is no
///         built-in and no existing file is an OptionError listing the forms).
REMESH_API TensorField parse_tensor_field(const std::string& spec, const MeshData& mesh);

}  // namespace remesh

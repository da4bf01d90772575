#pragma once
/// @file quality.hpp
/// @brief Quality measures of a single tetrahedron and their gradients with
/// respect to its fourth vertex (reference chapter 2, Tables 2.1 and 2.2), and
/// the thresholds of the thresholded means (Table 4.1, §4.3).
///
/// Conventions: a tet (a,b,c,d) is positively oriented when
/// (b-a)x(c-a).(d-a) > 0 (see types.hpp). Every measure is positive for a
/// positively oriented tet, zero for a degenerate one and negative for an
/// inverted one (§2.1), and is invariant under rotation, translation and
/// uniform scaling. Larger is better.

#include <remesh/export.hpp>
#include <remesh/tensor_field.hpp>
#include <remesh/types.hpp>

#include <array>
#include <string>

namespace remesh {

/// @brief The tetrahedron quality measures of §2.1.
enum class Measure {
    min_sine,          ///< smallest sine of the six dihedral angles (§2.1.1); equilateral: 2√2/3
    biased_min_sine,   ///< as min_sine, obtuse angles' sines scaled by obtuse_bias (§2.1.2)
    volume_length,     ///< 6√2 V / ℓrms³ (§2.1.3); equilateral: 1
    radius_ratio,      ///< 3 r_in / R_circ, signed by the volume (§2.1.4); equilateral: 1
    sqrt_radius_ratio, ///< sign(V)·sqrt(|radius ratio|) (§2.1.4); equilateral: 1
};

/// @brief Short command-line name of a measure: "minsine", "biasedminsine",
/// "vlrms3", "radiusratio" or "sqrtradiusratio".
REMESH_API const char* measure_name(Measure m);

/// @brief Inverse of measure_name (case-insensitive).
/// @throws OptionError listing the valid names if @p name is not one of them.
REMESH_API Measure parse_measure(const std::string& name);

/// @brief Which measure to use, and its parameters.
struct QualityOptions {
    Measure measure = Measure::biased_min_sine;
    /// Factor applied to the sine of an obtuse dihedral angle by the biased
    /// minimum sine measure (an angle counts as obtuse when its cosine is below
    /// -1e-12, so that right angles with rounding error stay unbiased). The reference text (§2.1.2) uses 0.7; Stellar 1.0
    /// shipped with 0.75.
    double obtuse_bias = 0.7;
    /// Anisotropy (reference ch. 7): a scaling-tensor field E(x), or empty
    /// (default) for isotropic quality. When set, every measure, gradient
    /// and dihedral angle below is that of the tet's image in isotropic
    /// space, (E a, E b, E c, E d) with E evaluated at the barycenter
    /// (a+b+c+d)/4 (§7.1); size limits measure edges as |E(midpoint)(b−a)|.
    /// Orientation (validity) stays a physical-space exact predicate.
    TensorField tensor{};
};

/// @brief The image of tet abcd in isotropic space (§7.1): E (p − a) for
/// each vertex p, E = @p tensor at the barycenter (translated so that a maps
/// to the origin: the measures are translation invariant and this avoids
/// cancellation). With an empty @p tensor: the vertices translated by −a.
REMESH_API std::array<Vec3, 4> isotropic_image(const TensorField& tensor, const Vec3& a, const Vec3& b, const Vec3& c,
                                    const Vec3& d);

/// @brief Signed volume of tet abcd: (b-a)x(c-a).(d-a) / 6 (floating point).
REMESH_API double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// @brief The six dihedral angles of tet abcd in radians, in [0, π], in the
/// order of kEdgeVertex: entry e is the angle at edge (kEdgeVertex[e][0],
/// kEdgeVertex[e][1]) between the two faces containing it. Computed as
/// atan2(|n_k x n_l|, -n_k.n_l) from the face normals, so it is accurate near
/// 0 and π. Inversion does not change the angles (they are those of the
/// mirror image). Degenerate faces give angle 0 for the edges they touch.
REMESH_API std::array<double, 6> dihedral_angles(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// @brief dihedral_angles of the tet's isotropic-space image when
/// @p opt.tensor is set (§7.2: angles are reported in isotropic space),
/// otherwise exactly dihedral_angles(a, b, c, d).
REMESH_API std::array<double, 6> dihedral_angles(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c,
                                      const Vec3& d);

/// @brief Quality of tet abcd under @p opt.measure (Table 2.1).
REMESH_API double tet_quality(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// @brief Gradient of tet_quality with respect to the fourth vertex @p d
/// (Tables 2.1, 2.2). For the (biased) minimum sine measure this is the
/// gradient of the currently smallest (biased) sine, the first one in
/// kEdgeVertex order on ties. Zero for a tet with a zero-area face.
/// With a tensor field the gradient is taken through the map by the chain
/// rule: Eᵀ ∇' for the moving image vertex, plus the dependence of E on the
/// barycenter when E varies (central finite differences of E, step 1e-4
/// times the tet's longest edge).
REMESH_API Vec3 tet_quality_gradient(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// @brief The smooth quality functions a tet contributes to nonsmooth
/// (Freitag-Jones-Plassmann) smoothing of its fourth vertex @p d (§3.2.1).
///
/// For min_sine and biased_min_sine: six functions, the signed sines of the
/// dihedral angles in kEdgeVertex order (biased: multiplied by obtuse_bias when
/// the angle is obtuse), with their gradients with respect to d. Their minimum
/// is tet_quality. For the smooth measures: one function, the measure itself.
/// @param values receives the function values (at least 6 entries).
/// @param gradients receives the gradients with respect to d (at least 6 entries).
/// @return the number of functions written (6 or 1).
REMESH_API int quality_functions(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                      double values[6], Vec3 gradients[6]);

/// @brief Everything known about one tet, computed in one go (used by the
/// whole-mesh summary so that the geometry is evaluated once per tet).
struct TetMeasures {
    double volume = 0.0;             ///< signed volume
    double min_sine = 0.0;           ///< Measure::min_sine
    double biased_min_sine = 0.0;    ///< Measure::biased_min_sine with the given bias
    double volume_length = 0.0;      ///< Measure::volume_length
    double radius_ratio = 0.0;       ///< Measure::radius_ratio
    double sqrt_radius_ratio = 0.0;  ///< Measure::sqrt_radius_ratio
    std::array<double, 6> dihedral{};  ///< as dihedral_angles(), radians (zero if not requested)
    /// Cosines of the dihedral angles, kEdgeVertex order, -n_k.n_l/|n_k||n_l|
    /// clamped to [-1, 1] (1 for an edge of a zero-area face). Always filled.
    std::array<double, 6> dihedral_cos{};

    /// @brief The value of measure @p m.
    double get(Measure m) const;
};

/// @brief All measures and dihedral angles of tet abcd.
/// @param obtuse_bias bias of the biased minimum sine measure (§2.1.2).
/// @param with_angles compute TetMeasures::dihedral (six atan2 calls, the
///        dominant cost); the cosines are computed regardless.
REMESH_API TetMeasures tet_measures(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double obtuse_bias = 0.7,
                         bool with_angles = true);

/// @brief As above with @p opt.obtuse_bias; with @p opt.tensor set, the
/// measures, angles and cosines are those of the isotropic-space image while
/// TetMeasures::volume stays the physical signed volume.
REMESH_API TetMeasures tet_measures(const QualityOptions& opt, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                         bool with_angles = true);

/// @brief The seven thresholds of the thresholded means (Table 4.1):
/// sin 1°, 5°, 10°, 15°, 25°, 35°, 45° for the sine measures and
/// 0.1, 0.2, ..., 0.7 for the others.
REMESH_API std::array<double, 7> thresholded_mean_thresholds(Measure m);

}  // namespace remesh

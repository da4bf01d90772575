#pragma once
/// @file mesh_quality.hpp
/// @brief Whole-mesh quality summary: dihedral angle range and histogram,
/// worst tet under every measure, inverted tets, volume, and the thresholded
/// means used to judge the success of an improvement pass (reference §2.3,
/// §4.3, Table 4.1).

#include <remesh/export.hpp>
#include <remesh/quality.hpp>
#include <remesh/tet_mesh.hpp>

#include <array>
#include <string>
#include <vector>

namespace remesh {

/// @brief Summary of the alive tets of a mesh. For a mesh without tets every
/// double is 0 and the histogram is empty.
struct QualitySummary {
    long tets = 0;                  ///< alive tets
    long vertices = 0;              ///< alive vertices used by at least one alive tet
    double min_dihedral_deg = 0.0;  ///< smallest dihedral angle, degrees
    double max_dihedral_deg = 0.0;  ///< largest dihedral angle, degrees
    long inverted = 0;              ///< tets with exact orient3d <= 0 (inverted or degenerate)
    double worst_min_sine = 0.0;           ///< smallest Measure::min_sine
    double worst_biased_min_sine = 0.0;    ///< smallest Measure::biased_min_sine (with the options' bias)
    double worst_volume_length = 0.0;      ///< smallest Measure::volume_length
    double worst_radius_ratio = 0.0;       ///< smallest Measure::radius_ratio
    double worst_sqrt_radius_ratio = 0.0;  ///< smallest Measure::sqrt_radius_ratio
    double volume = 0.0;                   ///< sum of signed tet volumes
    /// Dihedral angles in 2° bins: bin i counts angles in [2i, 2i+2) degrees
    /// (bin 89 also holds 180°). An angle within 1e-9° below a bin edge is put
    /// in the upper bin, so that exact angles such as 60° or 90° computed with
    /// rounding land where they belong. Sums to 6 · tets.
    std::array<long, 90> dihedral_histogram{};
    /// Thresholded means m(x, M) for the seven thresholds of Table 4.1 of
    /// `measure` (see thresholded_mean_thresholds()), §4.3.
    std::array<double, 7> thresholded_means{};
    Measure measure = Measure::biased_min_sine;  ///< measure of thresholded_means
};

/// @brief Summarize the quality of the alive tets of @p mesh in one pass
/// (OpenMP-parallel when available; the result does not depend on the number
/// of threads; @p threads as in parallel.hpp, 0 = OpenMP's default).
REMESH_API QualitySummary summarize_quality(const TetMesh& mesh, const QualityOptions& opt = {}, int threads = 0);

/// @brief The same summary of every tet of @p mesh, as listed (a tet listed
/// with non-positive orientation counts as inverted; `vertices` counts the
/// points some tet uses), without building a TetMesh: equal to the summary
/// of TetMesh::from_data(mesh) when every tet is positively oriented.
REMESH_API QualitySummary summarize_quality(const MeshData& mesh, const QualityOptions& opt = {}, int threads = 0);

/// @brief Quality of every tet under @p opt, indexed by tet handle
/// (size tet_capacity()); dead slots hold +infinity. @p threads as in parallel.hpp.
REMESH_API std::vector<double> tet_qualities(const TetMesh& mesh, const QualityOptions& opt, int threads = 0);

/// @brief Thresholded mean m(x, M) of §4.3: the mean of min(q, x) over the
/// entries of @p qualities. Entries equal to +infinity (dead slots of
/// tet_qualities()) are skipped. Returns 0 if no entry is left.
REMESH_API double thresholded_mean(const std::vector<double>& qualities, double threshold);

/// @brief One JSON object with keys tets, vertices, min_dihedral, max_dihedral,
/// inverted, worst_minsine, worst_biasedminsine, worst_vlrms3,
/// worst_radiusratio, worst_sqrtradiusratio, volume, histogram (90 counts),
/// thresholds, thresholded_means, measure. Doubles are printed with 17
/// significant digits (they round-trip); non-finite values print as null.
REMESH_API std::string summary_to_json(const QualitySummary& s);

/// @brief What `remesh quality --json` prints for a summary made with @p opt:
/// summary_to_json(s), plus a key "tensor" with opt.tensor's description
/// when a tensor is set (the angles and measures are then isotropic-space).
REMESH_API std::string summary_to_json(const QualitySummary& s, const QualityOptions& opt);

/// @brief Human-readable multi-line report: counts, dihedral angle range,
/// worst qualities, thresholded means, and the non-empty histogram bins.
REMESH_API std::string summary_to_text(const QualitySummary& s);

}  // namespace remesh

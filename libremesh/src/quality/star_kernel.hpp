#pragma once
// The sine measures of every tet of a vertex star at once (internal header).
// Nonsmooth smoothing (ops/smoothing.cpp, §3.2) evaluates the six (biased)
// dihedral sines of each star tet and their gradients with respect to the
// moving vertex ~5 times per call and the values alone at each trial point
// of its line search: most of the time of a schedule. Here the fixed faces
// are stored as structure of arrays and evaluated kStarLanes tets at a time
// in SIMD registers (AVX2 where the CPU has it, chosen at load time; SSE2
// otherwise). Every lane performs exactly the floating-point operations of
// quality_functions(opt, face, d, ...) (opposite_face.hpp), with no fused
// multiply-add, so the results are bit-identical to it on any CPU.
#include "quality/opposite_face.hpp"

#include <vector>

namespace remesh {

/// Tets evaluated together (one 256-bit register of doubles).
constexpr int kStarLanes = 4;

/// The kernels use GCC's vector extensions and function clones; other
/// compilers (clang rejects 256-bit vector values without AVX) take the
/// scalar path: star_kernel_applies() is false and quality.cpp does not call
/// tet_min_sine. The results are the same either way.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
constexpr bool kSimdKernels = true;
#else
constexpr bool kSimdKernels = false;
#endif

/// The opposite faces of a star, field-major and padded to a multiple of
/// kStarLanes (padding lanes repeat the last face, so they compute finite
/// numbers that nobody reads).
class StarFaces {
public:
    /// Copies @p faces (the star of one vertex; may be empty).
    void assign(const std::vector<OppositeFace>& faces);
    int size() const { return m_size; }
    int padded() const { return m_padded; }
    /// Field @p f (see star_kernel.cpp) of tets [t, t + kStarLanes).
    const double* field(int f, int t) const { return m_data.data() + static_cast<std::size_t>(f) * m_padded + t; }

private:
    int m_size = 0, m_padded = 0;
    std::vector<double> m_data;
};

/// The (biased) min-sine quality of tet (a, b, c, d) with its faces and edges
/// across the lanes: tet_quality's value for the sine measures, bit for bit.
double tet_min_sine(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, bool biased, double bias);

/// Whether the star kernel evaluates @p opt: the (biased) min-sine measures
/// of isotropic space. Others go through quality_functions tet by tet.
bool star_kernel_applies(const QualityOptions& opt);

/// The six function values and gradients of every tet of the star at d:
/// values[6t + e], gradients[6t + e] as quality_functions(opt, face_t, d).
void star_sine_functions(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double* values,
                         Vec3* gradients);

/// The line-search form: the first tet (in order) whose quality at d is
/// <= floor, with @p quality its tet_quality; or -1 if there is none, and
/// then values/gradients of every tet (as star_sine_functions) and @p quality
/// the minimum over the star.
int star_sine_trial(const QualityOptions& opt, const StarFaces& star, const Vec3& d, double floor, double& quality,
                    double* values, Vec3* gradients);

}  // namespace remesh

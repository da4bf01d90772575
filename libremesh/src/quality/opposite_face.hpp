#pragma once
// Quality of a tet whose fourth vertex moves while the other three stay put
// (internal header): nonsmooth smoothing (ops/smoothing.cpp) evaluates every
// tet of a star dozens of times per vertex at different positions d of the
// smoothed vertex. The d-independent part of the geometry (the edges, normal,
// area and edge lengths of the opposite face abc) is computed once here.
// The functions below perform exactly the floating-point operations of
// tet_quality(opt, a, b, c, d) and quality_functions(opt, a, b, c, d, ...)
// (quality.hpp) and return bit-identical results.
#include <remesh/quality.hpp>

namespace remesh {

/// The two faces containing edge e (kEdgeVertex order): the faces opposite
/// the two vertices not on the edge.
constexpr int kEdgeFaces[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};

/// The measures whose quality functions are the six (biased) dihedral sines.
inline bool sine_measure(Measure m) { return m == Measure::min_sine || m == Measure::biased_min_sine; }

/// The fixed face (a, b, c) of a tet (a, b, c, d) with precomputed geometry.
struct OppositeFace {
    Vec3 a, b, c;
    Vec3 e01, e02, e12;  // b − a, c − a, c − b
    Vec3 n3;             // (c − a) × (b − a): outward normal of face abc, |n3| = 2 A_3
    double area3 = 0.0;  // A_3
    double len01 = 0.0, len02 = 0.0, len12 = 0.0;  // |b − a|, |c − a|, |c − b|
};

/// Fills @p f for the face (a, b, c).
void prepare_opposite_face(const Vec3& a, const Vec3& b, const Vec3& c, OppositeFace& f);

/// tet_quality(opt, f.a, f.b, f.c, d), bit for bit.
double tet_quality(const QualityOptions& opt, const OppositeFace& f, const Vec3& d);

/// quality_functions(opt, f.a, f.b, f.c, d, values, gradients), bit for bit.
int quality_functions(const QualityOptions& opt, const OppositeFace& f, const Vec3& d, double values[6],
                      Vec3 gradients[6]);

/// The line-search form: `quality` receives tet_quality(opt, f, d) (bit for
/// bit); the values, and the gradients only if quality > floor, as
/// quality_functions(opt, f, d, ...). Returns the number of functions.
int quality_functions_if_above(const QualityOptions& opt, const OppositeFace& f, const Vec3& d, double floor,
                               double& quality, double values[6], Vec3 gradients[6]);

}  // namespace remesh

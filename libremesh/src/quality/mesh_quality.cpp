// Whole-mesh quality summary (reference §2.3) and thresholded means (§4.3,
// Table 4.1). One pass over the alive tets; OpenMP-parallel over fixed-size
// chunks whose partial results are merged in chunk order, so the result is
// bit-identical for any number of threads.
#include <remesh/mesh_quality.hpp>

#include <remesh/parallel.hpp>
#include <remesh/predicates.hpp>

#include "core/parallel_util.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace remesh {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
constexpr int kChunk = 8192;

/// Sign of orient3d(a,b,c,d) (our convention, types.hpp): a floating-point
/// determinant with Shewchuk's static error bound, falling back to the exact
/// predicate only when the bound cannot certify the sign.
inline int orient_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const double adx = a.x() - d.x(), bdx = b.x() - d.x(), cdx = c.x() - d.x();
    const double ady = a.y() - d.y(), bdy = b.y() - d.y(), cdy = c.y() - d.y();
    const double adz = a.z() - d.z(), bdz = b.z() - d.z(), cdz = c.z() - d.z();
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    // Shewchuk's det[a-d, b-d, c-d], which is minus our orientation.
    const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    const double permanent = (std::abs(bdxcdy) + std::abs(cdxbdy)) * std::abs(adz) +
                             (std::abs(cdxady) + std::abs(adxcdy)) * std::abs(bdz) +
                             (std::abs(adxbdy) + std::abs(bdxady)) * std::abs(cdz);
    // o3derrboundA = (7 + 56 eps) eps ~ 7.77e-16; use a slightly larger bound.
    const double bound = 1e-15 * permanent;
    if (det > bound) return -1;
    if (-det > bound) return 1;
    return orient3d(a, b, c, d);
}

/// Histogram bins found from the cosine, so that no atan2/acos is evaluated
/// per angle: bin i starts at (2i - 1e-9) degrees
/// (see QualitySummary::dihedral_histogram). neg_edge_cos[i-1] =
/// -cos((2i - 1e-9)°) for i = 1..89, increasing; the bin of an angle with
/// cosine c is the number of bin starts it reaches, #{i : -c >= neg_edge_cos[i-1]}.
struct HistogramBins {
    std::array<double, 89> neg_edge_cos;
    HistogramBins() {
        for (int i = 1; i < 90; ++i) neg_edge_cos[i - 1] = -std::cos((2.0 * i - 1e-9) / kRadToDeg);
    }
    int bin(double cosine) const {
        // First guess from a cheap arccos (Abramowitz-Stegun 4.4.45, error
        // below 7e-5 rad, far less than a bin), then one exact correction step.
        const double x = std::abs(cosine);
        const double r = std::sqrt(std::max(0.0, 1.0 - x)) *
                         (1.5707288 + x * (-0.2121144 + x * (0.0742610 + x * -0.0187293)));
        const double angle = cosine >= 0.0 ? r : kPi - r;
        int b = std::clamp(static_cast<int>(angle * (90.0 / kPi)), 0, 89);
        if (b > 0 && -cosine < neg_edge_cos[static_cast<std::size_t>(b - 1)])
            --b;
        else if (b < 89 && -cosine >= neg_edge_cos[static_cast<std::size_t>(b)])
            ++b;
        return b;
    }
};

struct Partial {
    long tets = 0;
    long inverted = 0;
    double min_dihedral = kInf;
    double max_dihedral = -kInf;
    double max_cos = -kInf;  // largest dihedral cosine seen (smallest angle)
    double min_cos = kInf;   // smallest dihedral cosine seen (largest angle)
    double worst[5] = {kInf, kInf, kInf, kInf, kInf};
    double volume = 0.0;
    std::array<long, 90> histogram{};
    std::array<double, 7> threshold_deficits{};  // Σ max(0, x - q)
};

void write_double(std::ostringstream& os, double x) {
    if (std::isfinite(x))
        os << x;
    else
        os << "null";
}

}  // namespace

namespace {

// A MeshData read as summarize_impl reads a TetMesh: every tet and vertex alive.
struct MeshDataView {
    const MeshData& data;
    int tet_capacity() const { return static_cast<int>(data.tets.size()); }
    int vertex_capacity() const { return static_cast<int>(data.points.size()); }
    bool tet_alive(TetId) const { return true; }
    bool vertex_alive(VertexId) const { return true; }
    const TetVertices& tet(TetId t) const { return data.tets[static_cast<std::size_t>(t)]; }
    const Vec3& point(VertexId v) const { return data.points[static_cast<std::size_t>(v)]; }
};

template <class Mesh>
QualitySummary summarize_impl(const Mesh& mesh, const QualityOptions& opt, int requested_threads) {
    const int capacity = mesh.tet_capacity();
    const int nchunks = (capacity + kChunk - 1) / kChunk;
    const std::array<double, 7> thresholds = thresholded_mean_thresholds(opt.measure);
    std::vector<Partial> partials(static_cast<std::size_t>(nchunks));
    std::vector<unsigned char> used(static_cast<std::size_t>(mesh.vertex_capacity()), 0);
    const HistogramBins bins;
    const int threads = resolve_threads(requested_threads);

#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads > 1 && nchunks >= par::kMinParallelChunks)
#endif
    for (int chunk = 0; chunk < nchunks; ++chunk) {
        // Accumulate on this thread's stack: neighbouring entries of
        // `partials` share cache lines, and writing them per tet from two
        // threads would make the lines bounce between cores.
        Partial p;
        const int end = std::min(capacity, (chunk + 1) * kChunk);
        for (TetId t = chunk * kChunk; t < end; ++t) {
            if (!mesh.tet_alive(t)) continue;
            const TetVertices& tv = mesh.tet(t);
            for (VertexId v : tv) {
                // Read before writing: a vertex is in ~20 tets, and a write
                // per tet made the cache lines of `used` bounce between the
                // cores (this loop scaled 1.69x at 2 threads, tet_qualities 1.88x).
                unsigned char& u = used[static_cast<std::size_t>(v)];
                unsigned char seen;
#ifdef _OPENMP
#pragma omp atomic read
#endif
                seen = u;
                if (seen) continue;
#ifdef _OPENMP
#pragma omp atomic write
#endif
                u = 1;
            }
            const Vec3& a = mesh.point(tv[0]);
            const Vec3& b = mesh.point(tv[1]);
            const Vec3& c = mesh.point(tv[2]);
            const Vec3& d = mesh.point(tv[3]);
            // With a tensor (ch. 7) measures and angles are those of the
            // isotropic-space image; volume and orientation stay physical.
            const TetMeasures m = tet_measures(opt, a, b, c, d, /*with_angles=*/false);
            ++p.tets;
            if (orient_sign(a, b, c, d) <= 0) ++p.inverted;
            p.volume += m.volume;
            double mx = -kInf, mn = kInf;
            for (double cosine : m.dihedral_cos) {
                mx = std::max(mx, cosine);
                mn = std::min(mn, cosine);
                ++p.histogram[static_cast<std::size_t>(bins.bin(cosine))];
            }
            // The accurate (atan2) angles only for tets that may hold the
            // extreme angle of the chunk: few tets after the first ones.
            if (mx > p.max_cos || mn < p.min_cos) {
                const std::array<double, 6> angles = dihedral_angles(opt, a, b, c, d);
                const auto [lo, hi] = std::minmax_element(angles.begin(), angles.end());
                if (mx > p.max_cos) {
                    p.max_cos = mx;
                    p.min_dihedral = std::min(p.min_dihedral, *lo * kRadToDeg);
                }
                if (mn < p.min_cos) {
                    p.min_cos = mn;
                    p.max_dihedral = std::max(p.max_dihedral, *hi * kRadToDeg);
                }
            }
            p.worst[0] = std::min(p.worst[0], m.min_sine);
            p.worst[1] = std::min(p.worst[1], m.biased_min_sine);
            p.worst[2] = std::min(p.worst[2], m.volume_length);
            p.worst[3] = std::min(p.worst[3], m.radius_ratio);
            p.worst[4] = std::min(p.worst[4], m.sqrt_radius_ratio);
            const double q = m.get(opt.measure);
            for (int i = 0; i < 7; ++i)
                if (q < thresholds[i]) p.threshold_deficits[i] += thresholds[i] - q;
        }
        partials[static_cast<std::size_t>(chunk)] = p;
    }

    // Merge in chunk order (deterministic).
    Partial total;
    for (const Partial& p : partials) {
        total.tets += p.tets;
        total.inverted += p.inverted;
        total.min_dihedral = std::min(total.min_dihedral, p.min_dihedral);
        total.max_dihedral = std::max(total.max_dihedral, p.max_dihedral);
        for (int i = 0; i < 5; ++i) total.worst[i] = std::min(total.worst[i], p.worst[i]);
        total.volume += p.volume;
        for (int i = 0; i < 90; ++i) total.histogram[i] += p.histogram[i];
        for (int i = 0; i < 7; ++i) total.threshold_deficits[i] += p.threshold_deficits[i];
    }

    QualitySummary s;
    s.measure = opt.measure;
    s.tets = total.tets;
    // Integer counts per chunk: any order of addition gives the same total.
    const long nv = mesh.vertex_capacity();
    std::vector<long> used_count(static_cast<std::size_t>(par::chunk_count(nv)), 0);
    par::for_chunks(nv, threads, [&](long begin, long end, long c) {
        long k = 0;
        for (long v = begin; v < end; ++v) k += used[static_cast<std::size_t>(v)] && mesh.vertex_alive(static_cast<VertexId>(v));
        used_count[static_cast<std::size_t>(c)] = k;
    });
    for (long k : used_count) s.vertices += k;
    s.inverted = total.inverted;
    s.volume = total.volume;
    s.dihedral_histogram = total.histogram;
    if (total.tets > 0) {
        s.min_dihedral_deg = total.min_dihedral;
        s.max_dihedral_deg = total.max_dihedral;
        s.worst_min_sine = total.worst[0];
        s.worst_biased_min_sine = total.worst[1];
        s.worst_volume_length = total.worst[2];
        s.worst_radius_ratio = total.worst[3];
        s.worst_sqrt_radius_ratio = total.worst[4];
        // m(x) = x - Σ max(0, x - q) / n: exactly x when no tet is below x,
        // never above x, and accurate when few tets are bad.
        for (int i = 0; i < 7; ++i)
            s.thresholded_means[i] = thresholds[i] - total.threshold_deficits[i] / static_cast<double>(total.tets);
    }
    return s;
}

}  // namespace

QualitySummary summarize_quality(const TetMesh& mesh, const QualityOptions& opt, int threads) {
    return summarize_impl(mesh, opt, threads);
}

QualitySummary summarize_quality(const MeshData& mesh, const QualityOptions& opt, int threads) {
    return summarize_impl(MeshDataView{mesh}, opt, threads);
}

std::vector<double> tet_qualities(const TetMesh& mesh, const QualityOptions& opt, int threads) {
    const int capacity = mesh.tet_capacity();
    std::vector<double> q(static_cast<std::size_t>(capacity), kInf);
    // Each slot is written by one chunk: the result cannot depend on the threads.
    par::for_chunks(capacity, resolve_threads(threads), [&](long begin, long end, long) {
        for (long i = begin; i < end; ++i) {
            const auto t = static_cast<TetId>(i);
            if (!mesh.tet_alive(t)) continue;
            const TetVertices& tv = mesh.tet(t);
            q[static_cast<std::size_t>(t)] =
                tet_quality(opt, mesh.point(tv[0]), mesh.point(tv[1]), mesh.point(tv[2]), mesh.point(tv[3]));
        }
    });
    return q;
}

double thresholded_mean(const std::vector<double>& qualities, double threshold) {
    // §4.3: tets better than the threshold count as exactly the threshold.
    // Computed as x - Σ max(0, x - q) / n (see summarize_quality). Serial, but
    // summed per chunk of kChunk entries and the chunks in order: the same
    // association of the sum as summarize_quality's (whose chunks are of tet
    // handles, like tet_qualities' indices), and the one a parallel loop
    // over these chunks would give for any thread count.
    static_assert(par::kChunk == kChunk, "thresholded_mean must chunk like summarize_quality");
    double deficit = 0.0;
    long n = 0;
    const long size = static_cast<long>(qualities.size());
    for (long begin = 0; begin < size; begin += kChunk) {
        double part = 0.0;
        const long end = std::min(size, begin + kChunk);
        for (long i = begin; i < end; ++i) {
            const double q = qualities[static_cast<std::size_t>(i)];
            if (q == kInf) continue;
            if (q < threshold) part += threshold - q;
            ++n;
        }
        deficit += part;
    }
    return n > 0 ? threshold - deficit / static_cast<double>(n) : 0.0;
}

std::string summary_to_json(const QualitySummary& s) {
    std::ostringstream os;
    os << std::setprecision(17);
    os << "{\"tets\": " << s.tets << ", \"vertices\": " << s.vertices;
    os << ", \"min_dihedral\": ";
    write_double(os, s.min_dihedral_deg);
    os << ", \"max_dihedral\": ";
    write_double(os, s.max_dihedral_deg);
    os << ", \"inverted\": " << s.inverted;
    const std::pair<const char*, double> worst[] = {
        {"worst_minsine", s.worst_min_sine},           {"worst_biasedminsine", s.worst_biased_min_sine},
        {"worst_vlrms3", s.worst_volume_length},       {"worst_radiusratio", s.worst_radius_ratio},
        {"worst_sqrtradiusratio", s.worst_sqrt_radius_ratio}, {"volume", s.volume}};
    for (const auto& [key, value] : worst) {
        os << ", \"" << key << "\": ";
        write_double(os, value);
    }
    os << ", \"histogram\": [";
    for (std::size_t i = 0; i < s.dihedral_histogram.size(); ++i) os << (i ? ", " : "") << s.dihedral_histogram[i];
    os << "], \"thresholds\": [";
    const std::array<double, 7> thresholds = thresholded_mean_thresholds(s.measure);
    for (std::size_t i = 0; i < thresholds.size(); ++i) {
        os << (i ? ", " : "");
        write_double(os, thresholds[i]);
    }
    os << "], \"thresholded_means\": [";
    for (std::size_t i = 0; i < s.thresholded_means.size(); ++i) {
        os << (i ? ", " : "");
        write_double(os, s.thresholded_means[i]);
    }
    os << "], \"measure\": \"" << measure_name(s.measure) << "\"}";
    return os.str();
}

std::string summary_to_json(const QualitySummary& s, const QualityOptions& opt) {
    std::string json = summary_to_json(s);
    if (opt.tensor) {
        std::string d;
        for (char c : opt.tensor.description()) {
            if (c == '"' || c == '\\') d += '\\';
            d += c;
        }
        json.insert(json.size() - 1, ", \"tensor\": \"" + d + "\"");
    }
    return json;
}

std::string summary_to_text(const QualitySummary& s) {
    std::ostringstream os;
    os << "tets: " << s.tets << "  vertices: " << s.vertices << "  inverted: " << s.inverted << "\n";
    os << std::setprecision(12) << "volume: " << s.volume << "\n";
    os << std::fixed << std::setprecision(4);
    os << "dihedral angles: min " << s.min_dihedral_deg << " deg, max " << s.max_dihedral_deg << " deg\n";
    os << std::setprecision(6);
    os << "worst quality: minsine " << s.worst_min_sine << "  biasedminsine " << s.worst_biased_min_sine
       << "  vlrms3 " << s.worst_volume_length << "  radiusratio " << s.worst_radius_ratio << "  sqrtradiusratio "
       << s.worst_sqrt_radius_ratio << "\n";
    const std::array<double, 7> thresholds = thresholded_mean_thresholds(s.measure);
    os << "thresholded means (" << measure_name(s.measure) << "):";
    for (int i = 0; i < 7; ++i) os << "  " << std::setprecision(4) << thresholds[i] << ": " << std::setprecision(6)
                                   << s.thresholded_means[i];
    os << "\n";
    os << "dihedral histogram (2-degree bins, non-empty only):\n";
    long peak = 0;
    for (long count : s.dihedral_histogram) peak = std::max(peak, count);
    for (int i = 0; i < 90; ++i) {
        const long count = s.dihedral_histogram[static_cast<std::size_t>(i)];
        if (count == 0) continue;
        const int bar = static_cast<int>(std::ceil(40.0 * static_cast<double>(count) / static_cast<double>(peak)));
        os << "  [" << std::setw(3) << 2 * i << ", " << std::setw(3) << 2 * i + 2 << ") " << std::setw(10) << count
           << " " << std::string(static_cast<std::size_t>(bar), '#') << "\n";
    }
    return os.str();
}

}  // namespace remesh

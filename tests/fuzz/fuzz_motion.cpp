// The motion parameters of `remesh deform` (--motion, --axis, --angle,
// --fixed-fraction, --pinch-depth, --stretch-factor, --bow-amplitude), as
// the numbers CLI11 hands over: a Motion either rejects them with
// OptionError, or moves every point of the mesh to finite positions at
// every phase and inverts them (rest_position undoes position).
#include "fuzz_support.hpp"

#include "motion.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_generators.hpp>

#include <cmath>
#include <cstring>

namespace {

/// The input as fields: bytes, raw doubles (every bit pattern: NaN, inf,
/// huge, denormal) and short strings; zeros once it runs out. (Not
/// libFuzzer's FuzzedDataProvider: the replay build uses GCC, without it.)
class Fields {
public:
    Fields(const std::uint8_t* data, std::size_t size) : m_data(data), m_size(size) {}
    std::uint8_t byte() { return m_pos < m_size ? m_data[m_pos++] : 0; }
    double real() {
        std::uint8_t raw[8] = {};
        for (auto& b : raw) b = byte();
        double x;
        std::memcpy(&x, raw, sizeof x);
        return x;
    }
    std::string text() {
        std::string s;
        for (int n = byte() % 16; n > 0; --n) s += static_cast<char>(byte());
        return s;
    }

private:
    const std::uint8_t* m_data;
    std::size_t m_size, m_pos = 0;
};

const char* const kKinds[] = {"twist", "pinch", "stretch", "bow"};

std::string text(const remesh::Vec3& x) {
    return "(" + std::to_string(x.x()) + ", " + std::to_string(x.y()) + ", " + std::to_string(x.z()) + ")";
}

std::string text(const remesh::cli::MotionParameters& p) {
    return "kind " + std::to_string(static_cast<int>(p.kind)) + " axis " + std::to_string(p.axis) + " angle " +
           std::to_string(p.twist_degrees) + " fixed " + std::to_string(p.fixed_fraction) + " pinch " +
           std::to_string(p.pinch_depth) + " stretch " + std::to_string(p.stretch_factor) + " bow " +
           std::to_string(p.bow_amplitude);
}

void check_motion(const remesh::cli::Motion& motion, const remesh::cli::MotionParameters& p,
                  const std::vector<remesh::Vec3>& points) {
    for (const double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        for (const remesh::Vec3& x : points) {
            const remesh::Vec3 y = motion.position(x, s);
            if (!y.allFinite()) remesh::fuzz::finding("motion " + text(p) + " moves " + text(x) + " to " + text(y));
            const remesh::Vec3 back = motion.rest_position(y, s);
            // Rounding grows with the size of the motion's numbers.
            const double tol = 1e-6 * (1.0 + x.norm() + y.norm());
            if (!((back - x).norm() <= tol))
                remesh::fuzz::finding("motion " + text(p) + ": rest_position(position(" + text(x) + ")) = " + text(back));
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    Fields in(data, size);
    remesh::cli::MotionParameters p;
    try {
        const std::uint8_t kind = in.byte();
        p.kind = remesh::cli::parse_motion(kind >= 128 ? in.text() : kKinds[kind % 4]);
    } catch (const remesh::OptionError&) {
        return 0;
    }
    p.axis = in.byte() % 4 - 1;
    p.twist_degrees = in.real();
    p.fixed_fraction = in.real();
    p.pinch_depth = in.real();
    p.stretch_factor = in.real();
    p.bow_amplitude = in.real();
    // The mesh's extent matters too (lengths scale the deflections).
    const double scale = std::ldexp(1.0, in.byte() % 121 - 60);
    static const remesh::MeshData box = remesh::box_mesh({2, 1, 1}, remesh::Vec3::Zero(), remesh::Vec3(2, 1, 1));
    std::vector<remesh::Vec3> points = box.points;
    for (remesh::Vec3& x : points) x *= scale;
    try {
        const remesh::cli::Motion motion(p, points);
        check_motion(motion, p, points);
    } catch (const remesh::OptionError&) {
    }
    return 0;
}

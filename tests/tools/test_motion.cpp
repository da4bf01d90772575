// The scripted motions of `remesh deform`: each one is inverted exactly, so
// vertices created or moved by a repair get their true rest positions.
#include <catch2/catch.hpp>

#include "motion.hpp"

#include <random>

using namespace remesh;
using remesh::cli::Motion;
using remesh::cli::MotionKind;
using remesh::cli::MotionParameters;

TEST_CASE("every deform motion's rest_position inverts its position", "[cli][motion]") {
    const std::vector<Vec3> box{Vec3(0, 0, 0), Vec3(3, 1, 1)};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 1.2);  // also outside the box (vertices off the old domain)
    for (MotionKind kind : {MotionKind::twist, MotionKind::pinch, MotionKind::stretch, MotionKind::bow}) {
        MotionParameters p;
        p.kind = kind;
        const Motion motion(p, box);
        for (double s : {0.0, 0.3, 0.5, 0.8, 1.0}) {
            double worst = 0.0, moved = 0.0;
            for (int i = 0; i < 200; ++i) {
                const Vec3 x(3 * u(rng), u(rng), u(rng));
                const Vec3 y = motion.position(x, s);
                worst = std::max(worst, (motion.rest_position(y, s) - x).norm());
                moved = std::max(moved, (y - x).norm());
            }
            INFO("motion " << static_cast<int>(kind) << " at s = " << s);
            CHECK(worst < 1e-12);
            if (s > 0.0) CHECK(moved > 0.05);  // the motion really moves points, so the check can fail
        }
    }
}

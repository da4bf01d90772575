// Property test of the local operations as transactions: on the test meshes
// (as given and jittered), long random sequences of every operation, each
// randomly kept or rolled back. A rollback must restore the mesh bit for
// bit; after every commit the consistency checker must pass. Both with and
// without the improvement test (size control switches it off), and in both
// boundary modes that let boundary vertices move.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include "ops/edge_contraction.hpp"
#include "ops/edge_removal.hpp"
#include "ops/face_removal.hpp"
#include "ops/smoothing.hpp"
#include "passes/pass_settings.hpp"
#include "passes/vertex_insertion.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_io.hpp>

#include <random>
#include <string>

using namespace remesh;

namespace {

/// Every vertex moved by a seeded random offset of up to `scale` per
/// coordinate, halved until the mesh is still valid (no inverted tet).
MeshData jittered(const MeshData& in, double scale, std::uint64_t seed) {
    for (; scale > 1e-12; scale *= 0.5) {
        MeshData d = in;
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(-scale, scale);
        for (Vec3& p : d.points) p += Vec3(u(rng), u(rng), u(rng));
        try {
            (void)TetMesh::from_data(d);
            return d;
        } catch (const InvalidMeshError&) {
        }
    }
    return in;
}

TetId random_alive_tet(const TetMesh& m, std::mt19937_64& rng) {
    std::uniform_int_distribution<TetId> pick(0, m.tet_capacity() - 1);
    for (;;) {
        const TetId t = pick(rng);
        if (m.tet_alive(t)) return t;
    }
}

struct Tally {
    long committed_changes = 0, rolled_back_changes = 0;
};

/// One random operation on a random tet's elements, kept or rolled back.
void random_transaction(TetMesh& m, const PassSettings& ps, const OpContext& ctx, std::mt19937_64& rng, Tally& tally) {
    const TetId t = random_alive_tet(m, rng);
    const TetVertices v = m.tet(t);
    const int a = static_cast<int>(rng() % 4), b = (a + 1 + static_cast<int>(rng() % 3)) % 4;
    const TetMesh before = m;
    const Checkpoint cp = m.checkpoint();
    OpOutcome out;
    const int kind = static_cast<int>(rng() % 6);
    switch (kind) {
        case 0: out = remove_face(m, t, static_cast<int>(rng() % 4), ctx); break;
        case 1: out = remove_edge(m, t, v[a], v[b], ctx); break;
        case 2: out = smooth_vertex(m, v[a], ps.smooth, ctx); break;
        case 3: out = contract_edge(m, v[a], v[b], ps.contract, ctx); break;
        case 4: {
            const Vec3 p = 0.25 * (m.point(v[0]) + m.point(v[1]) + m.point(v[2]) + m.point(v[3]));
            out = attempt_insert(m, p, p, {t}, {}, ps.insert, ctx);
            break;
        }
        default: out = split_edge(m, v[a], v[b], ps.insert, ctx); break;
    }
    INFO("operation " << kind << " on tet " << t);
    if (rng() % 2) {
        m.rollback(cp);
        REQUIRE(m.bit_identical(before));
        if (out.changed) ++tally.rolled_back_changes;
    } else {
        m.commit(cp);
        const CheckReport rep = check_mesh(m);
        INFO(rep.to_string());
        REQUIRE(rep.ok());
        if (out.changed) ++tally.committed_changes;
    }
}

}  // namespace

TEST_CASE("random operations randomly rolled back: rollbacks bit-identical and commits valid", "[ops][property]") {
    for (const std::string name : {"cube1k", "lshape_delaunay", "ball2k"}) {
        const MeshData input = read_mesh(test::data_path(name + ".node"));
        for (const bool jitter : {false, true}) {
            for (const BoundaryMode mode : {BoundaryMode::constrained, BoundaryMode::quadric}) {
                const std::string label = name + (jitter ? " jittered" : "") + " " + boundary_mode_name(mode);
                SECTION(label) {
                    TetMesh m = TetMesh::from_data(jitter ? jittered(input, 0.01, 7) : input);
                    BoundaryOptions boundary;
                    boundary.mode = mode;
                    const PassSettings ps = pass_settings(boundary, OperationOptions{});
                    OpContext ctx = operation_context(QualityOptions{}, boundary, 1);
                    OpStatistics stats;
                    ctx.stats = &stats;
                    std::mt19937_64 rng(std::hash<std::string>{}(label));
                    Tally tally;
                    for (int i = 0; i < 300; ++i) {
                        // Half of the time as size control runs them: no
                        // improvement test, so far more operations succeed.
                        ctx.require_improvement = (i / 50) % 2 == 0;
                        random_transaction(m, ps, ctx, rng, tally);
                    }
                    // The sequence did change the mesh, both ways.
                    CHECK(tally.committed_changes >= 20);
                    CHECK(tally.rolled_back_changes >= 20);
                }
            }
        }
    }
}

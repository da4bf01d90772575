// Thread control and determinism of the parallel whole-mesh work:
// the same mesh, report, classification and error message for 1, 2 or 3
// threads, and no OpenMP setting changed by a library call.
#include <catch2/catch.hpp>

#include "core/parallel_util.hpp"
#include "support/test_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/parallel.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <fstream>
#include <random>
#include <string>
#ifdef _OPENMP
#include <omp.h>
#endif

using namespace remesh;

namespace {

const int kThreadCounts[] = {1, 2, 3};

/// A Kuhn cube with its interior vertices jittered (deterministically) and
/// its tet list shuffled, so sorting and reorientation have real work to do.
MeshData jittered_shuffled_cube(int n, unsigned seed) {
    MeshData d = test::jittered_kuhn_cube(n, seed);
    std::mt19937 rng(seed + 1);
    std::shuffle(d.tets.begin(), d.tets.end(), rng);
    // Reverse every third tet: from_data must reorient them.
    for (std::size_t t = 0; t < d.tets.size(); t += 3) std::swap(d.tets[t][2], d.tets[t][3]);
    return d;
}

/// The message of the InvalidMeshError that from_data throws, or "" if none.
std::string build_error(const MeshData& d, int threads) {
    try {
        TetMesh::from_data(d, nullptr, threads);
    } catch (const InvalidMeshError& e) {
        return e.what();
    }
    return {};
}

}  // namespace

TEST_CASE("resolve_threads: explicit counts are kept, 0 is OpenMP's default", "[core][parallel]") {
    CHECK(resolve_threads(0) >= 1);
    if (openmp_enabled()) {
        CHECK(resolve_threads(1) == 1);
        CHECK(resolve_threads(3) == 3);
#ifdef _OPENMP
        CHECK(resolve_threads(0) == omp_get_max_threads());
#endif
    } else {
        CHECK(resolve_threads(3) == 1);
    }
}

TEST_CASE("par::sort equals std::sort and par::first_index the serial scan", "[core][parallel]") {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> key(0, 999);
    std::vector<std::pair<int, int>> v(200000);
    for (int i = 0; i < static_cast<int>(v.size()); ++i) v[i] = {key(rng), i};  // (key, unique id): total order
    std::vector<std::pair<int, int>> expected = v;
    std::sort(expected.begin(), expected.end());
    for (int threads : {1, 2, 3, 4, 7}) {
        std::vector<std::pair<int, int>> w = v;
        par::sort(w, std::less<>(), threads);
        CHECK(w == expected);
    }
    const long n = 100000;
    for (long target : {0L, 1L, 8191L, 8192L, 50000L, 99999L}) {
        for (int threads : kThreadCounts) {
            // Every index >= target satisfies the predicate: the answer is target.
            CHECK(par::first_index(n, threads, [&](long i) { return i >= target; }) == target);
        }
    }
    CHECK(par::first_index(n, 2, [](long) { return false; }) == n);
    CHECK(par::first_index(0, 2, [](long) { return true; }) == 0);
}

TEST_CASE("from_data builds the same mesh and report for any thread count", "[core][parallel]") {
    const MeshData d = jittered_shuffled_cube(18, 5);  // 34992 tets: enough chunks to run in parallel
    BuildReport r1;
    const TetMesh reference = TetMesh::from_data(d, &r1, 1);
    CHECK(r1.reoriented_tets > 0);
    for (int threads : kThreadCounts) {
        BuildReport r;
        const TetMesh m = TetMesh::from_data(d, &r, threads);
        CHECK(m.bit_identical(reference));
        CHECK(r.reoriented_tets == r1.reoriented_tets);
        CHECK(r.isolated_vertices == r1.isolated_vertices);
        CHECK(r.ignored_faces == r1.ignored_faces);
    }
    // Boundary classification of the cube: 8 corners, 12 edges of 17 segment
    // vertices each, 6 faces of 17x17 facet vertices.
    TetMesh m = TetMesh::from_data(d, nullptr, 2);
    for (int threads : kThreadCounts) {
        ClassificationOptions o;
        o.threads = threads;
        const BoundaryClassification c = classify_boundary(m, o);
        CHECK(c.corner_vertices == 8);
        CHECK(c.segment_vertices == 12 * 17);
        CHECK(c.facet_vertices == 6 * 17 * 17);
        CHECK(m.bit_identical(reference));
    }
}

TEST_CASE("from_data reports the same (first) error for any thread count", "[core][parallel]") {
    const MeshData good = jittered_shuffled_cube(18, 6);  // 34992 tets
    const long nt = static_cast<long>(good.tets.size());

    // Two bad tets, far apart in the list: the first one is named (vertices
    // 0-3 lie on the cube's x edge, unjittered: a flat tet).
    MeshData degenerate = good;
    degenerate.tets[nt - 5] = {0, 1, 2, 2};
    degenerate.tets[9000] = {0, 1, 2, 3};
    MeshData bad_index = good;
    bad_index.tets[12000][1] = static_cast<VertexId>(good.points.size());
    bad_index.tets[9500][2] = -1;
    MeshData nonfinite = good;
    nonfinite.points[2000].y() = std::numeric_limits<double>::quiet_NaN();
    nonfinite.points[100].x() = std::numeric_limits<double>::infinity();
    MeshData duplicate = good;
    duplicate.tets[15000] = good.tets[20];
    duplicate.tets[9001] = good.tets[10];
    MeshData fold = good;  // a tet whose vertices are those of a neighbour's face plus a far vertex
    {
        // Replace tet 12345 by a copy of tet 7 with one vertex exchanged:
        // faces then end up shared by three tets somewhere.
        TetVertices v = good.tets[7];
        v[3] = good.tets[8000][0] == v[0] ? good.tets[8000][1] : good.tets[8000][0];
        fold.tets[12345] = v;
    }

    for (const MeshData* d : {&degenerate, &bad_index, &nonfinite, &duplicate, &fold}) {
        const std::string reference = build_error(*d, 1);
        CHECK_FALSE(reference.empty());
        for (int threads : kThreadCounts) CHECK(build_error(*d, threads) == reference);
    }
    CHECK(build_error(degenerate, 2).find("tet 9000 (0 1 2 3) is degenerate") != std::string::npos);
    CHECK(build_error(bad_index, 2).find("tet 9500 ") != std::string::npos);
    CHECK(build_error(nonfinite, 2).find("vertex 100 ") != std::string::npos);
    CHECK(build_error(duplicate, 2).find("duplicate tets") != std::string::npos);
}

TEST_CASE("quality summary and tet qualities do not depend on QualityOptions::threads", "[quality][parallel]") {
    const TetMesh mesh = TetMesh::from_data(jittered_shuffled_cube(18, 7));  // 34992 tets: 5 chunks
    for (Measure measure : {Measure::biased_min_sine, Measure::volume_length, Measure::radius_ratio}) {
        QualityOptions o;
        o.measure = measure;
        const std::string reference = summary_to_json(summarize_quality(mesh, o, 1));
        const std::vector<double> q1 = tet_qualities(mesh, o, 1);
        for (int threads : kThreadCounts) {
            CHECK(summary_to_json(summarize_quality(mesh, o, threads)) == reference);
            CHECK(tet_qualities(mesh, o, threads) == q1);
        }
    }
}

TEST_CASE("a library call leaves OpenMP's settings as they were", "[core][parallel]") {
#ifdef _OPENMP
    const int before = omp_get_max_threads();
    const TetMesh mesh = TetMesh::from_data(test::kuhn_cube(12), nullptr, before + 2);
    (void)summarize_quality(mesh, {}, before + 2);
    CHECK(omp_get_max_threads() == before);
#else
    SUCCEED("built without OpenMP");
#endif
}

TEST_CASE("a shared corpus mesh loads identically with 1 and 2 threads", "[core][parallel][io]") {
    const std::string path = test::shared_mesh_path("cube10k.node");
    if (!test::have_shared_meshes() || !std::ifstream(path)) {
        SUCCEED("shared meshes not available");
        return;
    }
    BuildReport r1, r2;
    const TetMesh a = load_mesh(path, &r1, 1);
    const TetMesh b = load_mesh(path, &r2, 2);
    CHECK(a.bit_identical(b));
    CHECK(r1.reoriented_tets == r2.reoriented_tets);
    CHECK(summary_to_json(summarize_quality(a, {}, 1)) == summary_to_json(summarize_quality(b, {}, 2)));
}

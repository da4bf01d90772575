// Whole-mesh work at 1 thread vs N threads, with the
// outputs compared for equality (same output is part of the target).
//
//   remesh_bench_parallel [--mesh PATH | --cells N] [--threads N] [--repeat R]
//
// Default input: the jittered Kuhn cube with 55^3 cells (998,250 tets).
// Prints, per task, the median and the minimum wall time of R runs at 1 and
// at N threads, the speed-up of the minima (the least disturbed runs on a
// shared machine) and whether the outputs were identical; the load average
// before and after, so that noisy figures can be recognized. Exit 1 if any
// output differed.
#include "bench_support.hpp"

#include <remesh/boundary.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/parallel.hpp>
#include <remesh/tet_mesh.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <sys/resource.h>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

using remesh::bench::load_average;

struct Timing {
    double median = 0, min = 0;
    double cpu = 0;  ///< CPU seconds of the whole process per run (all threads), mean
};

double process_cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// Runs fn `repeat` times (after one warm-up run), returns wall-time statistics
/// and the mean CPU time per run.
Timing time_runs(int repeat, const std::function<void()>& fn) {
    fn();
    std::vector<double> s;
    const double c0 = process_cpu_seconds();
    for (int r = 0; r < repeat; ++r) {
        const auto t0 = Clock::now();
        fn();
        s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    }
    const double cpu = (process_cpu_seconds() - c0) / repeat;
    std::sort(s.begin(), s.end());
    return {s[s.size() / 2], s.front(), cpu};
}

// cpu ratio = CPU time at N threads / CPU time at 1 thread: the work the
// parallel version adds (runtime, spinning, merging). On a machine whose
// other cores are busy (or where the scheduler shares CPU per session, as
// Linux autogroup does) wall times cannot show a speed-up; N / cpu ratio is
// then the bound on the speed-up with N free cores and balanced chunks.
void report(const char* task, long items, int threads, const Timing& one, const Timing& many, bool same) {
    const double ratio = one.cpu > 0 ? many.cpu / one.cpu : 0.0;
    std::printf("%-34s %9.2f %9.2f %9.2f %9.2f   %5.2fx   %6.1f M/s   cpu %5.2f (bound %4.2fx)   %s\n", task,
                1e3 * one.median, 1e3 * one.min, 1e3 * many.median, 1e3 * many.min, one.min / many.min,
                1e-6 * static_cast<double>(items) / many.min, ratio, ratio > 0 ? threads / ratio : 0.0,
                same ? "same output" : "OUTPUT DIFFERS");
}

}  // namespace

int main(int argc, char** argv) {
    std::string mesh_path;
    int cells = 55, threads = 2, repeat = 7;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&] { return remesh::bench::option_value(argc, argv, i); };
        if (a == "--mesh") mesh_path = next();
        else if (a == "--cells") cells = std::atoi(next());
        else if (a == "--threads") threads = std::atoi(next());
        else if (a == "--repeat") repeat = std::atoi(next());
        else {
            std::fprintf(stderr, "usage: %s [--mesh PATH | --cells N] [--threads N] [--repeat R]\n", argv[0]);
            return 2;
        }
    }
    if (threads < 1 || repeat < 1 || cells < 1) return 2;
    const remesh::MeshData data = mesh_path.empty() ? remesh::bench::jittered_cube(cells) : remesh::read_mesh(mesh_path);
    std::printf("input: %s, %zu tets, %zu vertices\n",
                mesh_path.empty() ? ("jittered Kuhn cube " + std::to_string(cells) + "^3").c_str() : mesh_path.c_str(),
                data.tets.size(), data.points.size());
    std::printf("machine: %u hardware threads, OpenMP %s; load average before: %s\n",
                std::thread::hardware_concurrency(), remesh::openmp_enabled() ? "on" : "OFF", load_average().c_str());
    std::printf("%-34s %9s %9s %9s %9s   %6s   %10s\n", "task (ms; 1 thread | N threads)", "1:median", "1:min",
                "N:median", "N:min", "speedup", "N:items/s");
    bool all_same = true;
    const long ntets = static_cast<long>(data.tets.size());

    // Whole-mesh quality evaluation (summary: five measures, histogram, thresholded means).
    const remesh::TetMesh mesh = remesh::TetMesh::from_data(data, nullptr, threads);
    {
        const remesh::QualityOptions q;
        std::string s1, sn;
        const Timing one = time_runs(repeat, [&] { s1 = remesh::summary_to_json(remesh::summarize_quality(mesh, q, 1)); });
        const Timing many =
            time_runs(repeat, [&] { sn = remesh::summary_to_json(remesh::summarize_quality(mesh, q, threads)); });
        all_same &= s1 == sn;
        report("summarize_quality", ntets, threads, one, many, s1 == sn);
    }
    {
        const remesh::QualityOptions q;
        std::vector<double> v1, vn;
        const Timing one = time_runs(repeat, [&] { v1 = remesh::tet_qualities(mesh, q, 1); });
        const Timing many = time_runs(repeat, [&] { vn = remesh::tet_qualities(mesh, q, threads); });
        const bool same = std::memcmp(v1.data(), vn.data(), v1.size() * sizeof(double)) == 0 && v1.size() == vn.size();
        all_same &= same;
        report("tet_qualities (biased min sine)", ntets, threads, one, many, same);
    }
    // Mesh build: validation, adjacency, manifold checks, boundary classification.
    {
        const int build_repeat = std::max(1, repeat / 2);
        remesh::TetMesh m1, mn;
        const Timing one = time_runs(build_repeat, [&] { m1 = remesh::TetMesh::from_data(data, nullptr, 1); });
        const Timing many = time_runs(build_repeat, [&] { mn = remesh::TetMesh::from_data(data, nullptr, threads); });
        const bool same = m1.bit_identical(mn);
        all_same &= same;
        report("TetMesh::from_data", ntets, threads, one, many, same);
    }
    {
        remesh::TetMesh m1 = mesh, mn = mesh;
        remesh::ClassificationOptions b1, bn;
        b1.threads = 1;
        bn.threads = threads;
        const Timing one = time_runs(repeat, [&] { remesh::classify_boundary(m1, b1); });
        const Timing many = time_runs(repeat, [&] { remesh::classify_boundary(mn, bn); });
        const bool same = m1.bit_identical(mn);
        all_same &= same;
        report("classify_boundary", static_cast<long>(data.points.size()), threads, one, many, same);
    }
    std::printf("threads N = %d; load average after: %s\n", threads, load_average().c_str());
    return all_same ? 0 : 1;
}

// The static schedule (improve_mesh) on one mesh at a given
// thread count, for a fixed amount of work: --rounds caps the main-loop rounds
// (ImproveOptions::max_rounds) instead of a time limit, so runs at different
// thread counts do the same passes and their times compare.
//
//   remesh_bench_improve MESH --threads N [--rounds R] [--output FILE] [--sequential]
//
// The library runs the global passes as speculative rounds from 10^5 tets on
// (ImproveOptions::pass_scheduling = automatic); this benchmark switches them
// on for any mesh unless --sequential.
//
// Prints wall seconds, process CPU seconds (all threads), the load average
// before and after, the passes run and the quality before/after, and the
// sums of the speculative rounds' debug lines (test phases = parallel work,
// commit phases + syncs = serial work; with the rest of the wall time, also
// serial, they bound the speed-up independently of the machine's load). With
// --output the improved mesh is written (cmp the files of two runs).
//
// From a run at one thread it also projects the wall time at 2-16 threads,
// pass by pass (every debug line is one pass in rounds): the commit phases
// and the rest stay serial, and a round's tests are shared among N threads
// in whole tests, so a round of k tests takes ceil(k / N) / k of its
// one-thread test time (k = the pass's tests per round on average). It
// ignores what more threads add (syncing more copies, memory bandwidth, the
// spread of test durations within a round), so it bounds the speed-up from
// above; the 2-thread run measured against its projection says how close.
#include "bench_support.hpp"

#include <remesh/improve.hpp>
#include <remesh/mesh_io.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

namespace {

using remesh::bench::load_average;

double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
    std::string mesh_path, output;
    int threads = 1, rounds = 1000;
    bool sequential = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&] { return remesh::bench::option_value(argc, argv, i); };
        if (a == "--threads") threads = std::atoi(next());
        else if (a == "--rounds") rounds = std::atoi(next());
        else if (a == "--output") output = next();
        else if (a == "--sequential") sequential = true;
        else if (mesh_path.empty() && a[0] != '-') mesh_path = a;
        else {
            std::fprintf(stderr, "usage: %s MESH --threads N [--rounds R] [--output FILE] [--sequential]\n", argv[0]);
            return 2;
        }
    }
    if (mesh_path.empty()) {
        std::fprintf(stderr, "usage: %s MESH --threads N [--rounds R] [--output FILE] [--sequential]\n", argv[0]);
        return 2;
    }
    remesh::TetMesh mesh = remesh::load_mesh(mesh_path, nullptr, threads);
    remesh::ImproveOptions o;
    o.parallel.threads = threads;
    o.advanced.max_rounds = rounds;
    o.parallel.scheduling = sequential ? remesh::PassScheduling::sequential : remesh::PassScheduling::speculative;
    const std::string load_before = load_average();
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    double test_s = 0, serial_s = 0;
    long rounds_run = 0, deferrals = 0, helper = 0, replayed = 0, reruns = 0;
    struct PassInRounds {
        double tests_per_round, test_seconds;
    };
    std::vector<PassInRounds> in_rounds;
    const remesh::Logger log(
        [&](remesh::LogLevel, const std::string& m) {
            long c = 0, rr = 0, d = 0, h = 0, rp = 0, rx = 0;
            int t = 0;
            double a = 0, b = 0;
            if (std::sscanf(m.c_str(),
                            "speculative rounds: %ld candidates, %ld rounds, %ld deferrals, %d threads, test %lf s, "
                            "commit+sync %lf s, %ld tests by helper threads, %ld replayed, %ld re-run",
                            &c, &rr, &d, &t, &a, &b, &h, &rp, &rx) >= 7) {
                replayed += rp;
                reruns += rx;
                helper += h;
                test_s += a;
                serial_s += b;
                rounds_run += rr;
                deferrals += d;
                if (rr > 0) in_rounds.push_back({static_cast<double>(c + d) / static_cast<double>(rr), a});
            }
        },
        remesh::LogLevel::debug);
    const remesh::ImproveResult r = remesh::improve_mesh(mesh, o, log);
    const double cpu = cpu_seconds() - c0;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("mesh %s threads %d rounds %d\n", mesh_path.c_str(), threads, rounds);
    std::printf("wall %.2f s  cpu %.2f s  load before %s  after %s\n", wall, cpu, load_before.c_str(),
                load_average().c_str());
    std::printf("passes %zu  stop: %s\n", r.passes.size(), r.stop_reason.c_str());
    std::printf("speculative rounds %ld (deferrals %ld, tests by helper threads %ld): test phases %.2f s, "
                "commit+sync %.2f s, rest %.2f s\n",
                rounds_run, deferrals, helper, test_s, serial_s, wall - test_s - serial_s);
    std::printf("commits of successful tests: %ld replayed, %ld re-run\n", replayed, reruns);
    if (threads == 1) {
        const double serial = wall - test_s;  // commit phases, syncs and everything outside the rounds
        std::printf("serial fraction %.3f (%zu passes in rounds); projected wall (speed-up):", serial / wall,
                    in_rounds.size());
        for (int n : {2, 4, 8, 16}) {
            double t = serial;
            for (const PassInRounds& p : in_rounds)
                t += p.test_seconds * std::ceil(p.tests_per_round / n) / std::max(1.0, p.tests_per_round);
            std::printf("  %d: %.1f s (%.2fx)", n, t, wall / t);
        }
        std::printf("\n");
    }
    std::printf("tets %ld -> %ld  dihedral %.2f/%.2f -> %.2f/%.2f\n", static_cast<long>(r.before.tets),
                static_cast<long>(r.after.tets), r.before.min_dihedral_deg, r.before.max_dihedral_deg,
                r.after.min_dihedral_deg, r.after.max_dihedral_deg);
    double last = 0;
    for (const auto& p : r.passes) {
        std::printf("  pass %-12s %7.2f s  (ends at %7.2f s, %ld tets)\n", p.name.c_str(), p.elapsed - last, p.elapsed,
                    static_cast<long>(p.tets));
        last = p.elapsed;
    }
    for (const auto& op : r.operations)
        std::printf("  %-22s %10ld attempts %8ld successes %8.2f s\n", op.name.c_str(), op.attempts, op.successes,
                    op.seconds);
    if (!output.empty()) remesh::write_mesh(output, mesh.to_data());
    return 0;
}

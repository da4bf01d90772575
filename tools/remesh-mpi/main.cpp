// remesh-mpi: distributed improvement on MPI (libremesh_mpi, distributed.hpp).
//   mpirun -np N remesh-mpi improve IN -o OUT [the options of remesh improve]
//          [--iterations K] [--min-gain G] [--band-layers L] [--band-weight W]
// IN: a .pvtu (piece i read by rank i mod N) or any mesh file (read by rank
// 0 and scattered). OUT: a .pvtu (one piece per rank) or any other mesh file
// (gathered on rank 0). Only rank 0 prints. Every rank exits with the same
// code: 0, 2 for a bad input or option (on any rank), 1 for an internal error.
#include "cli.hpp"
#include "improve_flags.hpp"
#include "process_memory.hpp"

#include <remesh/distributed.hpp>
#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>

#include <mpi.h>
#include <sys/resource.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace {

using namespace remesh;
using namespace remesh::cli;

struct MpiArgs {
    ImproveArgs improve;
    DistributedOptions distributed;
    bool verbose = false;  // rank 0 prints its whole log, its part's schedule included
};

double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

std::string json_list(const std::vector<double>& v) {
    std::ostringstream o;
    o << std::setprecision(6) << "[";
    for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
    return o.str() + "]";
}

std::string stats_json(const DistributedResult& r, int ranks, const std::vector<double>& rss,
                       const std::vector<double>& private_mib, const std::vector<double>& cpu, double seconds) {
    std::ostringstream o;
    o << std::setprecision(10) << "{\"ranks\": " << ranks << ", \"seconds\": " << seconds
      << ", \"before\": {\"tets\": " << r.before.tets << ", \"min_dihedral\": " << r.before.min_dihedral_deg
      << ", \"max_dihedral\": " << r.before.max_dihedral_deg << "}, \"after\": {\"tets\": " << r.after.tets
      << ", \"min_dihedral\": " << r.after.min_dihedral_deg << ", \"max_dihedral\": " << r.after.max_dihedral_deg
      << ", \"worst_quality\": " << r.after.worst_quality << "}, \"kept_round\": " << r.kept_round << ", \"stop_reason\": \"" << r.stop_reason
      << "\", \"peak_rss_mib\": " << json_list(rss) << ", \"peak_private_mib\": " << json_list(private_mib)
      << ", \"cpu_seconds\": " << json_list(cpu) << ", \"rounds\": [";
    for (std::size_t i = 0; i < r.rounds.size(); ++i) {
        const DistributedRound& d = r.rounds[i];
        std::vector<double> tets(d.rank_tets.begin(), d.rank_tets.end());
        o << (i ? ", " : "") << "{\"min_dihedral\": " << d.after.min_dihedral_deg << ", \"max_dihedral\": "
          << d.after.max_dihedral_deg << ", \"tets\": " << d.after.tets << ", \"interface_faces\": " << d.interface_faces
          << ", \"migrated_tets\": " << d.migrated_tets << ", \"improved_tets\": " << d.improved_tets << ", \"bytes_sent\": " << d.bytes_sent
          << ", \"seconds\": " << d.seconds << ", \"improve_cpu_seconds\": " << json_list(d.improve_cpu_seconds)
          << ", \"rank_tets\": " << json_list(tets) << "}";
    }
    return o.str() + "]}";
}

void add_distributed_flags(CLI::App* sub, DistributedOptions& d) {
    sub->add_option("--iterations", d.iterations, "Improvement rounds; each after the first moves the interfaces first")
        ->capture_default_str();
    sub->add_option("--min-gain", d.min_gain,
                    "Stop after round 2 or later once a round raised the worst quality by less than this (0 = never)")
        ->capture_default_str();
    sub->add_option("--band-layers", d.band_layers,
                    "Vertex rings around the old interfaces that the repartition keeps inside parts")
        ->capture_default_str();
    sub->add_option("--band-weight", d.band_weight, "Dual-graph edge weight inside that band (1 elsewhere)")
        ->capture_default_str();
    sub->add_flag("--band-rounds", [&d](std::int64_t) { d.whole_rounds = false; },
                  "Rounds after the first improve only the band around the interfaces the previous round froze "
                  "(less work, lower quality; default: every round improves the whole part)");
    sub->add_flag("--last-round", [&d](std::int64_t) { d.keep_best_round = false; },
                  "Return the last round's mesh (default: the best round's: higher worst quality, then the lower "
                  "maximum dihedral angle)");
    sub->add_option("--imbalance", d.imbalance, "The partitioner's load imbalance ratio")->capture_default_str();
}

// The run on this rank; throws the same DistributedError on every rank.
int run(const MpiArgs& a, int rank, int ranks) {
    const MemoryProbe memory;
    DistributedOptions o = a.distributed;
    o.improve = improve_options(a.improve);
    if (has_mesh_options(a.improve))
        throw OptionError("remesh-mpi: size control and --tensor need the whole mesh; not supported yet");
    const std::string& out = a.improve.output;
    if (out.size() < 5 || out.compare(out.size() - 5, 5, ".pvtu") != 0) mesh_format(out);  // before the work
    const auto t0 = MPI_Wtime();
    Logger log;
    if (rank == 0 && !a.improve.quiet)
        log = Logger([verbose = a.verbose](LogLevel, const std::string& m) {
            if (verbose || m.rfind("distributed", 0) == 0) std::cout << m << "\n" << std::flush;
        });
    MeshPart part = read_distributed(MPI_COMM_WORLD, a.improve.input);
    const DistributedResult r = improve_distributed(MPI_COMM_WORLD, part, o, log);
    write_distributed(MPI_COMM_WORLD, a.improve.output, part);
    const double seconds = MPI_Wtime() - t0;
    std::vector<double> rss(static_cast<std::size_t>(ranks)), private_mib(rss.size());
    const double my_rss = memory.peak_rss_mib(), my_private = memory.peak_private_mib();
    MPI_Gather(&my_rss, 1, MPI_DOUBLE, rss.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    MPI_Gather(&my_private, 1, MPI_DOUBLE, private_mib.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    std::vector<double> cpu(static_cast<std::size_t>(ranks));
    const double my_cpu = cpu_seconds();
    MPI_Gather(&my_cpu, 1, MPI_DOUBLE, cpu.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    if (rank != 0) return kOk;
    if (!a.improve.stats.empty()) {
        std::ofstream f(a.improve.stats);
        f << stats_json(r, ranks, rss, private_mib, cpu, seconds) << "\n";
        if (!f) throw IoError(a.improve.stats, 0, "cannot write statistics");
    }
    if (!a.improve.quiet)
        std::cout << std::fixed << std::setprecision(2) << "before: " << r.before.min_dihedral_deg << "-"
                  << r.before.max_dihedral_deg << " deg, " << r.before.tets << " tets\n"
                  << "after:  " << r.after.min_dihedral_deg << "-" << r.after.max_dihedral_deg << " deg, "
                  << r.after.tets << " tets\n"
                  << "time:   " << seconds << " s on " << ranks << " ranks (" << r.stop_reason
                  << (r.kept_round != static_cast<int>(r.rounds.size()) ? "; round " + std::to_string(r.kept_round) + "'s mesh kept" : "")
                  << ")\n"
                  << "wrote " << a.improve.output << "\n";
    return kOk;
}

int guarded_run(const MpiArgs& a, int rank, int ranks) {
    try {
        return run(a, rank, ranks);
    } catch (const DistributedError& e) {
        if (rank == 0) std::cerr << "remesh-mpi: error: " << e.what() << "\n";
        return kBadInput;
    } catch (const OptionError& e) {  // the same options on every rank: the same error
        if (rank == 0) std::cerr << "remesh-mpi: error: " << e.what() << "\n";
        return kBadInput;
    } catch (const IoError& e) {  // the output's extension, checked on every rank before any work
        if (rank == 0) std::cerr << "remesh-mpi: error: " << e.what() << "\n";
        return kBadInput;
    } catch (const std::exception& e) {
        std::cerr << "remesh-mpi: internal error on rank " << rank << ": " << e.what() << "\n";
        MPI_Abort(MPI_COMM_WORLD, kInternal);  // the other ranks may wait in a collective
        return kInternal;
    }
}

// Every allocation above 128 KiB gets its own mapping, returned to the
// system when freed. glibc otherwise raises that threshold as large arrays
// are freed and keeps their pages in the heap, so a rank's improvement
// started on top of what the face linking, the partitioner and the
// migration's buffers had left: 70-74 MiB peak per rank instead of 57-59 at
// N = 4 on armadillo_large (docs/distributed.md). A process setting, so the
// host's (this tool's), not the library's.
void return_large_arrays_to_the_system() {
#ifdef __GLIBC__
    mallopt(M_MMAP_THRESHOLD, 128 * 1024);
    mallopt(M_TRIM_THRESHOLD, 128 * 1024);
#endif
}

}  // namespace

int main(int argc, char** argv) {
    return_large_arrays_to_the_system();
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_MULTIPLE, &provided);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    CLI::App app{"remesh-mpi: distributed tetrahedral mesh improvement on MPI (libremesh)"};
    app.require_subcommand(1);
    MpiArgs a;
    CLI::App* sub = app.add_subcommand("improve", "Improve a mesh on every rank (ParMmg's scheme, libremesh's schedule)");
    sub->add_option("input", a.improve.input, "Input mesh (.pvtu: one piece per rank or more; else read by rank 0)")->required();
    sub->add_option("-o,--output", a.improve.output, "Output (.pvtu: one piece per rank; else gathered on rank 0)")->required();
    add_improve_flags(sub, a.improve);
    add_distributed_flags(sub, a.distributed);
    sub->add_flag("--verbose", a.verbose, "Rank 0 prints its whole log (its part's passes too), not only the rounds");
    int code = kOk;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (rank == 0) code = app.exit(e);
        else code = e.get_exit_code() == 0 ? 0 : kBadInput;
        if (code != 0) code = kBadInput;
        MPI_Finalize();
        return code;
    }
    if (provided < MPI_THREAD_MULTIPLE) {
        if (rank == 0) std::cerr << "remesh-mpi: error: the MPI library does not provide MPI_THREAD_MULTIPLE (PT-Scotch needs it)\n";
        MPI_Finalize();
        return kInternal;
    }
    code = guarded_run(a, rank, ranks);
    MPI_Finalize();
    return code;
}

// improve_distributed (distributed.hpp): the rounds of ParMmg's scheme.
//
//   partition the dual graph (unit weights), migrate
//   round 1:    improve every part with its interfaces frozen (improve_part)
//   round 2..K: improve the band around the last round's interfaces, now
//               inside the parts (band_improve.hpp)
//   each round: number the new vertices
//               unless the last round (or the stopping rule holds):
//                 weigh the dual graph's edges in the band around the
//                 interfaces just frozen, partition again, rename parts to
//                 keep tets in place, migrate
//   keep the best round's mesh (keep_best_round)
//   check the global mesh (check_distributed)
//
// The band's edges weigh band_weight, so the new cut runs outside it: the
// tets that the last round froze (those at an interface vertex) lie two
// rings inside a part in the next one and get improved there.
#include "distributed/mpi/comm.hpp"
#include "distributed/mpi/band_improve.hpp"
#include "distributed/mpi/face_links.hpp"
#include "distributed/mpi/migration.hpp"
#include "distributed/mpi/part_state.hpp"
#include "distributed/mpi/partition.hpp"
#include "distributed/mpi/pinch_repair.hpp"

#include <remesh/distributed.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>
#include <utility>

namespace remesh {

namespace {

void validate(const DistributedOptions& o) {
    validate_improve_options(o.improve);
    if (o.iterations < 1) throw OptionError("iterations: need at least 1, got " + std::to_string(o.iterations));
    if (!(o.min_gain >= 0)) throw OptionError("min_gain: need >= 0, got " + std::to_string(o.min_gain));
    if (o.band_layers < 1) throw OptionError("band_layers: need at least 1, got " + std::to_string(o.band_layers));
    if (o.band_weight < 1) throw OptionError("band_weight: need at least 1, got " + std::to_string(o.band_weight));
    if (!(o.imbalance > 0 && o.imbalance < 1))
        throw OptionError("imbalance: need a ratio in (0, 1), got " + std::to_string(o.imbalance));
}

// Partition (band-weighted unless `band` is empty) and migrate; returns the
// tets that changed rank (global) and adds the bytes sent to *bytes.
long repartition(const mpi::Comm& c, MeshPart& part, const std::vector<std::uint8_t>& band,
                 const DistributedOptions& o, double* bytes, std::vector<std::uint8_t>* tags, const Logger& log) {
    // Phases (remesh-mpi --verbose prints them): where a round's time and
    // a rank's memory go between its improvements.
    auto phase = [&, t0 = std::chrono::steady_clock::now()](const std::string& what) {
        log.info("repartition: " + what + " after " +
                  std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) + " s");
    };
    std::string problem;
    std::vector<int> parts;
    {
        // The links go before the migration, which links the new parts
        // again: two sets at once made the rank's peak (armadillo_large,
        // N = 4).
        mpi::FaceLinks links = mpi::link_faces(c, part, band, bytes, &problem);
        mpi::agree_on_problem(c, problem);
        phase("faces linked");
        parts = mpi::partition_tets(c, std::move(links), part.mesh.tets.size(), band, o.band_weight, o.imbalance,
                                    &problem);
    }
    mpi::agree_on_problem(c, problem);
    phase("partitioned");
    const std::vector<int> destination = mpi::parts_to_ranks(c, parts);
    long moved = 0;
    for (int d : destination) moved += d != c.rank;
    *bytes += mpi::migrate_tagged(c, part, destination, tags);
    phase("migrated");
    // Parts must not pinch along an edge (pinch_repair.hpp); pinched
    // vertices are improve_part's business.
    const long repaired = mpi::repair_edge_pinches(c, part, 20, bytes, tags);
    phase("edge pinches repaired");
    return static_cast<long>(mpi::sum(c, static_cast<long long>(moved))) + repaired;
}

// keep_best_round's order: the worst quality first (ties within min_gain),
// then the dihedral range, maximum first.
bool better_round(const DistributedQuality& a, const DistributedQuality& b, double min_gain) {
    if (a.worst_quality > b.worst_quality + min_gain) return true;
    if (a.worst_quality < b.worst_quality - min_gain) return false;
    if (a.max_dihedral_deg != b.max_dihedral_deg) return a.max_dihedral_deg < b.max_dihedral_deg;
    return a.min_dihedral_deg > b.min_dihedral_deg;
}

std::string angles(const DistributedQuality& q) {
    return std::to_string(q.min_dihedral_deg) + "-" + std::to_string(q.max_dihedral_deg) + " deg, " +
           std::to_string(q.tets) + " tets";
}

}  // namespace

DistributedResult improve_distributed(MPI_Comm comm, MeshPart& part, const DistributedOptions& o, const Logger& log) {
    const mpi::Comm c(comm);
    mpi::agree_on_errors(c, [&] { validate(o); });
    DistributedResult result;
    double bytes = 0;
    auto t0 = std::chrono::steady_clock::now();
    std::vector<std::uint8_t> tags;  // per point: a vertex of the interfaces the last round froze
    long moved = repartition(c, part, {}, o, &bytes, nullptr, log);
    // After the first partition: the input's own distribution may pinch.
    // The schedule's size-based choices (automatic speculative passes, the
    // resize escape) are each part's, made from its own size: deterministic
    // for a given N, and a rank on one core gains nothing from speculative
    // rounds but their per-thread mesh copies.
    const ImproveOptions& options = o.improve;
    const int threads = options.parallel.threads;
    mpi::agree_on_errors(c, [&] { result.before = mpi::global_quality(c, part, options.quality, threads); });
    log.info("distributed: " + std::to_string(c.size) + " ranks, before: " + angles(result.before));
    MeshPart best_part;  // keep_best_round: the best round's parts, while a later one runs
    int best_round = 0;
    for (int round = 1; round <= o.iterations; ++round) {
        DistributedRound r;
        r.migrated_tets = moved;
        r.interface_faces = static_cast<long>(mpi::sum(c, static_cast<long long>(part.interface_faces.size())) / 2);
        for (long long n : mpi::all_values(c, static_cast<long long>(part.mesh.tets.size()))) r.rank_tets.push_back(static_cast<long>(n));
        r.bytes_sent = mpi::sum(c, bytes);  // what made this round's parts
        bytes = 0;
        const double cpu0 = mpi::process_cpu_seconds();
        long worked = 0;
        mpi::agree_on_errors(c, [&] {
            if (part.mesh.tets.empty()) return;
            if (round == 1 || o.whole_rounds) {
                improve_part(part, options, log);
                worked = static_cast<long>(part.mesh.tets.size());
            } else {
                worked = mpi::improve_band(part, tags, o.band_layers + 1, options, log);
            }
        });
        r.improve_cpu_seconds = mpi::all_values(c, mpi::process_cpu_seconds() - cpu0);
        r.improved_tets = static_cast<long>(mpi::sum(c, static_cast<long long>(worked)));
        mpi::number_new_vertices(c, part);
        find_interfaces(comm, part);  // a band round leaves the list stale
        mpi::agree_on_errors(c, [&] { r.after = mpi::global_quality(c, part, options.quality, threads); });
        const double previous = result.rounds.empty() ? result.before.worst_quality : result.rounds.back().after.worst_quality;
        const bool last = round == o.iterations;
        const bool stalled = round >= 2 && o.min_gain > 0 && r.after.worst_quality - previous < o.min_gain;
        log.info("distributed round " + std::to_string(round) + ": " + angles(r.after) + ", " +
                 std::to_string(r.interface_faces) + " interface faces, " + std::to_string(moved) + " tets migrated, " +
                 std::to_string(r.improved_tets) + " tets improved");
        const bool best = best_round == 0 || better_round(r.after, result.rounds[best_round - 1].after, o.min_gain);
        if (best) best_round = round;
        if (!last && !stalled) {
            if (best && o.keep_best_round) best_part = part;
            // The band around the interfaces this round froze: kept inside
            // the next parts, and improved by the next round.
            tags.assign(part.mesh.points.size(), 0);
            for (const auto& f : part.interface_faces)
                for (VertexId v : f) tags[static_cast<std::size_t>(v)] = 1;
            moved = repartition(c, part, mpi::interface_band(part, o.band_layers), o, &bytes, &tags, log);
        }
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        t0 = std::chrono::steady_clock::now();
        result.rounds.push_back(r);
        if (last) result.stop_reason = std::to_string(o.iterations) + " rounds";
        if (stalled) {
            result.stop_reason = "round " + std::to_string(round) + " raised the worst quality by less than min_gain";
            break;
        }
    }
    result.kept_round = static_cast<int>(result.rounds.size());
    if (o.keep_best_round && best_round != result.kept_round) {
        part = std::move(best_part);
        result.kept_round = best_round;
        log.info("distributed: round " + std::to_string(best_round) + "'s mesh kept (" +
                 angles(result.rounds[best_round - 1].after) + ")");
    }
    result.after = result.rounds[result.kept_round - 1].after;
    if (o.final_check) {
        const DistributedCheck check = check_distributed(comm, part);
        mpi::agree_on_problem(c, check.ok() ? "" : "final check: " + check.problems.front());
    }
    return result;
}

}  // namespace remesh

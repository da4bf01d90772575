// DynamicMesher (dynamic.hpp): one step = move the vertices, find the tets out
// of bounds, repair them inside one journal transaction, read the remeshed
// region off the journal, and build the transfer maps from it (ch. 8).
#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/parallel.hpp>

#include "core/parallel_util.hpp"
#include "core/spec_text.hpp"
#include "core/tet_mesh_internals.hpp"

#include "dynamic/dynamic_schedule.hpp"
#include "dynamic/remeshed_region.hpp"
#include "dynamic/safe_fraction.hpp"
#include "dynamic/transfer_maps.hpp"
#include "passes/pass_settings.hpp"
#include "passes/speculative_rounds.hpp"
#include "passes/surface_reference.hpp"
#include "size/size_limits.hpp"

#include <remesh/size_field.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

namespace remesh {

const char* step_status_name(StepStatus s) {
    switch (s) {
        case StepStatus::unchanged: return "unchanged";
        case StepStatus::repaired: return "repaired";
        case StepStatus::bounds_not_met: return "bounds_not_met";
        case StepStatus::inverted_input: return "inverted_input";
    }
    return "?";
}

const char* dynamic_schedule_name(DynamicSchedule s) {
    switch (s) {
        case DynamicSchedule::dynamic: return "dynamic";
        case DynamicSchedule::static_until_bounds: return "static";
        case DynamicSchedule::none: return "none";
    }
    return "?";
}

DynamicSchedule parse_dynamic_schedule(const std::string& name) {
    static constexpr DynamicSchedule all[] = {DynamicSchedule::dynamic, DynamicSchedule::static_until_bounds,
                                              DynamicSchedule::none};
    return spec::choice(name, all, dynamic_schedule_name, "schedule");
}

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

void validate_dynamic_options(const DynamicOptions& o) {
    if (o.min_quality > 0.0) {
        if (!(o.min_quality < 1.0)) throw OptionError("min_quality must be in (0, 1), got " + std::to_string(o.min_quality));
    } else {
        if (!(o.min_dihedral >= 0.0 && o.min_dihedral < 70.5))
            throw OptionError("min_dihedral must be in [0, 70.5) degrees, got " + std::to_string(o.min_dihedral));
        if (!(o.max_dihedral > 70.5 && o.max_dihedral <= 180.0))
            throw OptionError("max_dihedral must be in (70.5, 180] degrees, got " + std::to_string(o.max_dihedral));
    }
    validate_quality_options(o.quality);
    validate_boundary_options(o.boundary);
    validate_size_options(o.sizes);
    validate_parallel_options(o.parallel);
    if (o.max_substeps < 1) throw OptionError("max_substeps must be >= 1, got " + std::to_string(o.max_substeps));
    const DynamicTuning& a = o.advanced;
    if (a.max_rounds < 1) throw OptionError("advanced.max_rounds must be >= 1, got " + std::to_string(a.max_rounds));
    if (!(a.min_volume_length >= 0.0 && a.min_volume_length < 1.0))
        throw OptionError("advanced.min_volume_length must be in [0, 1), got " + std::to_string(a.min_volume_length));
    if (!(a.substep_margin > 0.0 && a.substep_margin < 1.0))
        throw OptionError("advanced.substep_margin must be in (0, 1), got " + std::to_string(a.substep_margin));
    if (!(a.max_tet_growth >= 1.0) || !std::isfinite(a.max_tet_growth))
        throw OptionError("advanced.max_tet_growth must be a finite number >= 1, got " + std::to_string(a.max_tet_growth));
    if (!(a.max_step_work > 0.0) || !std::isfinite(a.max_step_work))
        throw OptionError("advanced.max_step_work must be a finite number > 0, got " + std::to_string(a.max_step_work));
    if (!(a.topological_mean_gain >= 0))
        throw OptionError("advanced.topological_mean_gain must be >= 0, got " + std::to_string(a.topological_mean_gain));
}

namespace {

/// Whole-mesh figures of a step: bad and inverted counts, dihedral extremes,
/// volume; with the figures of each fixed chunk of tet handles they were
/// merged from (par::kChunk), so that a rescan after a local repair
/// recomputes only the chunks it touched.
struct Scan {
    long bad = 0, inverted = 0;
    double min_dihedral = 180.0, max_dihedral = 0.0, volume = 0.0;
    std::vector<TetId> bad_tets;  ///< in handle order
    std::vector<Scan> chunks;
};

Scan scan_chunk(const TetMesh& mesh, const QualityBound& bound, long begin, long end) {
    Scan s;
    for (long i = begin; i < end; ++i) {
        const auto t = static_cast<TetId>(i);
        if (!mesh.tet_alive(t)) continue;
        const TetVertices& v = mesh.tet(t);
        const bool positive = positively_oriented(mesh, v);
        s.inverted += !positive;
        // One angle evaluation per tet serves both the bound and the extremes
        // (this scan is the whole cost of a step without bad tets).
        const auto a = dihedral_angles(bound.quality, mesh.point(v[0]), mesh.point(v[1]), mesh.point(v[2]), mesh.point(v[3]));
        const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
        const bool bad = bound.min_quality > 0.0 ? bound.bad(mesh, t) : !positive || *lo < bound.min_angle || *hi > bound.max_angle;
        if (bad) s.bad_tets.push_back(t);
        s.bad += bad;
        s.min_dihedral = std::min(s.min_dihedral, *lo / kDeg);
        s.max_dihedral = std::max(s.max_dihedral, *hi / kDeg);
        s.volume += mesh.volume(t);
    }
    return s;
}

/// Merges the chunks in chunk order: the volume sum associates the same way
/// whichever chunks were recomputed, and for any thread count.
void merge_chunks(const TetMesh& mesh, Scan& s) {
    s.bad = s.inverted = 0;
    s.min_dihedral = 180.0, s.max_dihedral = 0.0, s.volume = 0.0;
    s.bad_tets.clear();
    for (const Scan& p : s.chunks) {
        s.bad_tets.insert(s.bad_tets.end(), p.bad_tets.begin(), p.bad_tets.end());
        s.bad += p.bad;
        s.inverted += p.inverted;
        s.min_dihedral = std::min(s.min_dihedral, p.min_dihedral);
        s.max_dihedral = std::max(s.max_dihedral, p.max_dihedral);
        s.volume += p.volume;
    }
    if (mesh.num_tets() == 0) s.min_dihedral = s.max_dihedral = 0.0;
}

Scan scan(const TetMesh& mesh, const QualityBound& bound, int threads) {
    const long capacity = mesh.tet_capacity();
    Scan s;
    s.chunks.resize(static_cast<size_t>(par::chunk_count(capacity)));
    par::for_chunks(capacity, resolve_threads(threads), [&](long begin, long end, long chunk) {
        s.chunks[static_cast<size_t>(chunk)] = scan_chunk(mesh, bound, begin, end);
    });
    merge_chunks(mesh, s);
    return s;
}

/// Adds the wall time of its scope to one figure of StepStats::Times.
class PhaseTimer {
public:
    explicit PhaseTimer(double& total) : m_total(total), m_start(std::chrono::steady_clock::now()) {}
    ~PhaseTimer() { m_total += std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count(); }
    PhaseTimer(const PhaseTimer&) = delete;
    PhaseTimer& operator=(const PhaseTimer&) = delete;

private:
    double& m_total;
    std::chrono::steady_clock::time_point m_start;
};

/// The scan of the mesh after a repair whose journal is `changes`, from the
/// scan before it: only the chunks holding a tet it removed, created or
/// reshaped (a star of a moved vertex) are recomputed. Equal to a full scan.
Scan rescan(const TetMesh& mesh, const QualityBound& bound, const Scan& before, const JournalChanges& changes) {
    const long capacity = mesh.tet_capacity();
    const auto chunks = static_cast<size_t>(par::chunk_count(capacity));
    std::vector<char> dirty(chunks, 0);
    for (size_t c = before.chunks.size(); c < chunks; ++c) dirty[c] = 1;  // the mesh grew
    auto mark = [&](TetId t) {
        if (t >= 0 && t < capacity) dirty[static_cast<size_t>(t / par::kChunk)] = 1;
    };
    for (const auto& e : changes.tets) mark(e.tet);
    std::vector<TetId> star;
    for (const auto& v : changes.vertices)
        if (mesh.vertex_alive(v.vertex)) {
            mesh.vertex_star(v.vertex, star);
            for (TetId t : star) mark(t);
        }
    Scan s;
    s.chunks.resize(chunks);
    for (size_t c = 0; c < chunks; ++c) {
        const long begin = static_cast<long>(c) * par::kChunk, end = std::min(capacity, begin + par::kChunk);
        s.chunks[c] = dirty[c] || c >= before.chunks.size() ? scan_chunk(mesh, bound, begin, end) : before.chunks[c];
    }
    merge_chunks(mesh, s);
    return s;
}

}  // namespace

/// Most sweeps of the repair over the bad tets in one sub-step.
constexpr int kRepairSweeps = 4;

// Hidden although nested in an exported class: its members (and their lambdas)
// are internals.
struct __attribute__((visibility("hidden"))) DynamicMesher::Impl {
    DynamicOptions opt;
    Logger log;
    TetMesh mesh;
    std::optional<SurfaceReference> surface;  // hausdorff mode: the current repair's reference surface
    MeshData data;                        // current compact mesh
    std::vector<VertexId> vertex_handle;  // compact index → handle
    std::vector<std::uint8_t> fixed;
    Numbering numbering;
    QualityBound bound;
    long steps = 0;
    long step_start_tets = 0;  // the work caps' reference: tets when the step started (all its sub-steps)
    long step_work = 0;        // ImproveTet work of the step so far (DynamicTuning::max_step_work)
    double cumulative = 0.0, cumulative_topological = 0.0;
    std::unique_ptr<SizeLimits> size_limits;  // null: no size control
    SpeculativeRounds rounds;                 // per-thread copies of the repair's speculative rounds

    Impl(const MeshData& d, DynamicOptions o, Logger l) : opt(std::move(o)), log(std::move(l)) {
        validate_dynamic_options(opt);
        mesh = TetMesh::from_data(d, nullptr, opt.parallel.threads);
        bound.quality = opt.quality;
        bound.min_quality = opt.min_quality;
        bound.min_angle = opt.min_dihedral * kDeg;
        bound.max_angle = opt.max_dihedral * kDeg;
        if (opt.sizes.active()) {
            // §6.2 with the dynamic defaults s, l = 0.5, 1.5 (the static
            // schedule's keep_input range is wider: it has no motion to follow).
            const SizeField field = opt.sizes.keep_input
                                        ? SizeField::constant(median_edge_length(mesh, opt.quality.tensor))
                                        : opt.sizes.field;
            size_limits = std::make_unique<SizeLimits>(field, opt.sizes.shortest != 0 ? opt.sizes.shortest : 0.5,
                                                       opt.sizes.longest != 0 ? opt.sizes.longest : 1.5,
                                                       opt.quality.tensor);
        }
        refresh();
    }

    void refresh() {
        data = mesh.to_data();
        numbering = Numbering::of(mesh);
        vertex_handle.assign(numbering.vertices, kNone);
        fixed.assign(numbering.vertices, 0);
        for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
            if (numbering.vertex_index[v] >= 0) {
                vertex_handle[numbering.vertex_index[v]] = v;
                fixed[numbering.vertex_index[v]] = mesh.vertex_data(v).fixed ? 1 : 0;
            }
    }

    /// The repair's boundary mode: the options', or the quadric mode when a
    /// hausdorff-mode repair is relaxed (relax_bound).
    BoundaryOptions repair_boundary(bool relaxed) const {
        BoundaryOptions b = effective_boundary(opt.boundary);
        if (relaxed) b.mode = BoundaryMode::quadric;
        return b;
    }

    OpContext context(OpStatistics& stats, bool relaxed = false) const {
        OpContext ctx = operation_context(opt.quality, repair_boundary(relaxed), opt.parallel.threads);
        ctx.stats = &stats;
        ctx.logger = &log;
        if (surface && !relaxed) ctx.surface_bound = surface->bound();
        // A tet between four fixed vertices (a clamped region) can only be
        // repaired by flips — never by smoothing — and not at all under
        // keep_fixed_tets: none may be created outside the bounds.
        ctx.accept = [b = bound](const TetMesh& m, const std::vector<TetId>& created) {
            if (m.protected_removals() != 0) return false;
            for (TetId t : created) {
                if (!m.tet_alive(t)) continue;
                const TetVertices& v = m.tet(t);
                const bool frozen = std::all_of(v.begin(), v.end(), [&](VertexId x) { return m.vertex_data(x).fixed; });
                if (frozen && b.bad(m, t)) return false;
            }
            return true;
        };
        ctx.min_volume_length = opt.advanced.min_volume_length;
        ctx.size_limits = size_limits.get();
        return ctx;
    }

    DynamicScheduleOptions schedule_options(bool relaxed = false) const {
        // Cavities may swallow free vertices (they leave the mesh, as in the
        // static schedule); a cavity that would swallow a fixed vertex is refused by
        // the protection of fixed vertices (TetMesh internals: set_protect_fixed).
        DynamicScheduleOptions s;
        s.bound = bound;
        s.passes = pass_settings(repair_boundary(relaxed), opt.operations);
        s.max_rounds = opt.advanced.max_rounds;
        s.max_tets = static_cast<long>(std::ceil(opt.advanced.max_tet_growth * step_start_tets));
        s.work_budget = std::max(0L, step_work_budget() - step_work);
        s.topological_mean_gain = opt.advanced.topological_mean_gain;
        return s;
    }

    long step_work_budget() const {
        return static_cast<long>(std::min(std::ceil(opt.advanced.max_step_work * static_cast<double>(step_start_tets)), 9e18));
    }

    /// `bad_tets`: the bad tets at the repair's start (the scan's), which
    /// spares the first sweep a whole-mesh pass.
    long repair(OpStatistics& stats, const std::vector<TetId>& bad_tets, bool relaxed = false) {
        if (opt.schedule == DynamicSchedule::static_until_bounds) {
            ImproveOptions io;
            io.quality = opt.quality;
            io.boundary = opt.boundary;
            io.operations = opt.operations;
            io.parallel = opt.parallel;
            if (opt.min_quality <= 0.0) {
                io.min_angle_goal = opt.min_dihedral;
                io.max_angle_goal = opt.max_dihedral;
            }
            // The mesh moves on: repaired tets keep a margin beyond the
            // bounds, or the next steps take them out again.
            io.advanced.smooth_past_goal = true;
            const ImproveResult r = improve_mesh(mesh, io, log);
            long ops = 0;
            for (const auto& c : r.operations) ops += c.successes;
            return ops;
        }
        const OpContext ctx = context(stats, relaxed);
        const bool speculative = uses_speculative_rounds(opt.parallel.scheduling, mesh.num_tets(), opt.parallel.speculative_min_tets);
        // Listing 8.1 visits each bad tet once; a repair in its
        // neighbourhood can turn a tet it failed on repairable (or make a
        // neighbour bad). Sweep again while the count of bad tets falls.
        DynamicScheduleResult r;
        long previous_bad = -1;
        for (int sweep = 0; sweep < kRepairSweeps; ++sweep) {
            r = dynamic_improve_mesh(mesh, schedule_options(relaxed), ctx, speculative ? &rounds : nullptr,
                                     sweep == 0 ? &bad_tets : nullptr);
            step_work += r.work;
            if (previous_bad >= 0 && r.bad_before >= previous_bad) break;
            if (r.capped > 0 || r.failed == 0) break;
            previous_bad = r.bad_before;
        }
        if (r.capped > 0) {
            const bool work_cap = step_work >= step_work_budget();
            log.warning("dynamic repair stopped at the work cap (" +
                        (work_cap ? std::to_string(step_work) + " work, max_step_work " + std::to_string(opt.advanced.max_step_work)
                                  : std::to_string(mesh.num_tets()) + " tets, max_tet_growth " +
                                        std::to_string(opt.advanced.max_tet_growth)) +
                        "): " + std::to_string(r.capped) + " bad tets not repaired");
        }
        long ops = 0;
        for (const auto& c : stats.ops) ops += c.successes;
        return ops;
    }

    /// Hausdorff mode: the tets a repair within the bound left out of the
    /// quality bounds are repaired again with the surface free to move as
    /// in the quadric mode (the dynamic default). Left bad, such a tet
    /// shrinks every following sub-step until the sub-step cap forces the
    /// motion through and inverts it (a twist of bunny_q at ε = 1e-3: 15 of
    /// 90 steps ended with inverted tets); an inverted tet is never an
    /// acceptable result, a surface beyond ε is reported (the measured
    /// distance in SurfaceReport, StepStats::bound_relaxed_tets). The
    /// relaxed repair has a work budget of its own, max_step_work again:
    /// the bounded one has often spent the step's. Returns its operations.
    long relax_bound(OpStatistics& stats, const Scan& before, const Checkpoint& cp, long& relaxed_tets) {
        const Scan now = rescan(mesh, bound, before, mesh.changes_since(cp));
        if (now.bad == 0) return 0;
        relaxed_tets += now.bad;
        const long bounded_work = step_work;
        step_work = 0;
        const long ops_before = [&] {
            long n = 0;
            for (const auto& c : stats.ops) n += c.successes;
            return n;
        }();
        const long ops = repair(stats, now.bad_tets, /*relaxed=*/true) - ops_before;
        step_work += bounded_work;
        log.info("hausdorff bound relaxed: " + std::to_string(now.bad) +
                 " tets out of bounds after the bounded repair, repaired with the surface free");
        return ops;
    }

    /// What one repair at the current positions did.
    struct Substep {
        Scan before, after;
        RemeshedRegion region;
        long operations = 0;
        SurfaceReport surface;  // hausdorff mode: against the surface at the repair's start
        long relaxed_tets = 0;  // hausdorff mode: bad tets repaired with the bound relaxed (relax_bound)
        StepStats::Times times;
    };

    /// Scans, repairs the out-of-bounds tets inside one transaction and scans
    /// again (the body of a step or of one of its sub-steps).
    Substep repair_here() {
        Substep s;
        {
            PhaseTimer timer(s.times.scan);
            s.before = scan(mesh, bound, opt.parallel.threads);
        }
        const bool act = s.before.bad > 0 && opt.schedule != DynamicSchedule::none;
        if (!act) {
            s.after = s.before;
            return s;
        }
        // A deforming body's boundary is re-read at its current shape:
        // facets where it is still flat, quadrics of its current faces (§3.2.5).
        {
            PhaseTimer timer(s.times.boundary);
            ClassificationOptions boundary;
            boundary.threads = opt.parallel.threads;
            classify_boundary(mesh, boundary);
            // Hausdorff mode: the repair's bound is relative to the surface it
            // starts from (features re-read there too). The static schedule
            // (static_until_bounds) sets up its own.
            surface.reset();
            const BoundaryOptions effective = effective_boundary(opt.boundary);
            if (effective.mode == BoundaryMode::hausdorff && opt.schedule != DynamicSchedule::static_until_bounds)
                surface.emplace(mesh, effective, opt.parallel.threads);
        }
        JournalChanges changes;
        {
            PhaseTimer timer(s.times.repair);
            TetMeshInternals::set_protect_fixed(mesh, true, opt.keep_fixed_tets);
            const Checkpoint cp = mesh.checkpoint();
            OpStatistics stats;
            bool repaired = true;
            try {
                s.operations = repair(stats, s.before.bad_tets);
                if (surface) s.operations += relax_bound(stats, s.before, cp, s.relaxed_tets);
            } catch (const std::logic_error& e) {
                // The operations assume a valid mesh; around tets the caller
                // inverted they can meet configurations they cannot handle.
                // Then the step keeps the given mesh (failed, input intact);
                // with valid input this is a library bug and is rethrown.
                mesh.rollback_nested(cp);
                TetMeshInternals::set_protect_fixed(mesh, false, false);
                if (s.before.inverted == 0) throw;
                log.warning(std::string("repair around inverted tets abandoned: ") + e.what());
                repaired = false;
            } catch (...) {
                mesh.rollback_nested(cp);  // the step's input state, then the caller sees the error
                TetMeshInternals::set_protect_fixed(mesh, false, false);
                throw;
            }
            if (repaired) {
                changes = mesh.changes_since(cp);
                s.region = find_remeshed_region(mesh, changes);
                mesh.commit(cp);
            }
            if (surface) s.surface = surface->report(mesh);
            TetMeshInternals::set_protect_fixed(mesh, false, false);
        }
        // Only what the repair touched is scanned again (the whole-mesh scan
        // is the cost of a step that needs no repair: on 10^6 tets a repair
        // of a few tets cost two of them).
        PhaseTimer timer(s.times.scan);
        s.after = rescan(mesh, bound, s.before, changes);
        if (opt.check_each_step) {
            const Scan full = scan(mesh, bound, opt.parallel.threads);
            if (full.bad != s.after.bad || full.inverted != s.after.inverted || full.min_dihedral != s.after.min_dihedral ||
                full.max_dihedral != s.after.max_dihedral || full.volume != s.after.volume)
                throw std::logic_error("dynamic step: the scan of the repaired region differs from a whole-mesh scan");
        }
        return s;
    }

    /// How far a sub-step goes, given the first collapse along the move.
    /// `substep_margin` of the way to it, but at least past the point where
    /// the collapsing tet leaves the bounds: a tet inside the bounds is not
    /// repaired, and a needle (nearly collinear corners, dihedral angles
    /// well inside the bounds, almost no volume) leaves them only just
    /// before it inverts. Stopping short of that would shrink every
    /// following sub-step by the margin while the tet stays untouched, until
    /// the sub-step cap; stopping between its exit and its collapse hands
    /// the repair a tet it must fix.
    double substep_fraction(const Collapse& collapse, const std::vector<Vec3>& displacement) const {
        const double margin_point = opt.advanced.substep_margin * collapse.fraction;
        const TetVertices& v = mesh.tet(collapse.tet);
        if (bound.bad(mesh, collapse.tet)) return margin_point;  // the repair sees it now
        auto corners_at = [&](double t) {
            std::array<Vec3, 4> p;
            for (int k = 0; k < 4; ++k) p[k] = mesh.point(v[k]) + t * displacement[v[k]];
            return p;
        };
        // Bad at the collapse, good now: bisect for a point where it turns bad.
        double good = 0.0, bad = collapse.fraction;
        for (int it = 0; it < 50 && bad - good > 1e-9 * collapse.fraction; ++it) {
            const double mid = 0.5 * (good + bad);
            (bound.bad(corners_at(mid)) ? bad : good) = mid;
        }
        return std::max(margin_point, bad + opt.advanced.substep_margin * (collapse.fraction - bad));
    }

    /// Moves every vertex toward its target (compact numbering) as far as no
    /// tet inverts: the whole way if the straight-line move, or else the
    /// targets themselves, keep every tet positive; otherwise
    /// `substep_margin` of the way to the first inversion
    /// (the cubic root of safe_fraction.hpp, confirmed with the exact
    /// predicate). `last`: the whole way regardless. Returns the fraction.
    double move_toward(const std::vector<Vec3>& target, bool last) {
        const size_t n = vertex_handle.size();
        auto move_all = [&](double t) {
            for (size_t i = 0; i < n; ++i) {
                const VertexId v = vertex_handle[i];
                mesh.move_vertex(v, t >= 1.0 ? target[i] : Vec3(data.points[i] + t * (target[i] - data.points[i])));
            }
        };
        if (last) {
            move_all(1.0);
            return 1.0;
        }
        std::vector<Vec3> displacement(mesh.vertex_capacity(), Vec3::Zero());
        for (size_t i = 0; i < n; ++i) displacement[vertex_handle[i]] = target[i] - data.points[i];
        const Collapse collapse = first_collapse(mesh, displacement, 0.0, opt.parallel.threads);
        if (collapse.fraction > 1.0) {
            move_all(1.0);
            return 1.0;
        }
        std::vector<std::uint8_t> positive(mesh.tet_capacity(), 0);
        for (TetId t = 0; t < mesh.tet_capacity(); ++t)
            positive[t] = mesh.tet_alive(t) && positively_oriented(mesh, mesh.tet(t));
        auto stays_positive = [&] {
            for (TetId k = 0; k < mesh.tet_capacity(); ++k)
                if (positive[k] && !positively_oriented(mesh, mesh.tet(k))) return false;
            return true;
        };
        // The straight line is the mesher's path, not the caller's: only the
        // targets are a state of the caller's. Targets where every tet stays
        // positive (a simulator's own step, which its line search keeps
        // valid) are taken at once, even if a tet collapses on the way —
        // sub-steps there would repair at positions the caller never had,
        // and carry new vertices' targets through the vertex map, which can
        // invert tets at targets that were valid.
        move_all(1.0);
        if (stays_positive()) return 1.0;
        double t = substep_fraction(collapse, displacement);
        for (int attempt = 0; attempt < 40; ++attempt, t *= 0.5) {
            move_all(t);
            if (stays_positive()) return t;
        }
        move_all(0.0);  // rounding defeats every fraction: stay (the cap ends the step)
        return 0.0;
    }

    /// One step: sub-steps toward `target` (null: repair in place) until the
    /// targets are reached or the cap forces the last one.
    StepResult run_step(const std::vector<Vec3>* target_in) {
        const auto t0 = std::chrono::steady_clock::now();
        StepResult res;
        StepStats& st = res.stats;
        st.step = ++steps;
        step_start_tets = mesh.num_tets();
        step_work = 0;
        std::vector<Vec3> target = target_in ? *target_in : std::vector<Vec3>{};
        TransferMaps maps = identity_transfer(numbering.tets, numbering.vertices);
        std::vector<std::uint8_t> changed_handle, created_handle;  // by tet handle, over all sub-steps
        Scan after;
        bool changed = false;
        for (int sub = 1;; ++sub) {
            // Without a repair (schedule none) sub-steps could not change anything.
            const bool last = sub >= opt.max_substeps || opt.schedule == DynamicSchedule::none;
            double t = 1.0;
            if (target_in) {
                PhaseTimer timer(st.times.motion);
                t = move_toward(target, last);
            }
            std::vector<Vec3> moved;  // positions before the repair (compact, old numbering)
            if (t < 1.0) {
                moved.resize(vertex_handle.size());
                for (size_t i = 0; i < moved.size(); ++i) moved[i] = mesh.point(vertex_handle[i]);
            }
            Substep s = repair_here();
            st.times.scan += s.times.scan;
            st.times.boundary += s.times.boundary;
            st.times.repair += s.times.repair;
            PhaseTimer output_timer(st.times.output);
            st.substeps = sub;
            st.operations += s.operations;
            st.bound_relaxed_tets += s.relaxed_tets;
            // The sub-step whose surface went farthest, relative to its bound.
            auto ratio = [](const SurfaceReport& r) { return r.bound > 0 ? r.hausdorff() / r.bound : 0.0; };
            if (s.surface.active && (!st.surface.active || ratio(s.surface) > ratio(st.surface))) st.surface = s.surface;
            if (sub == 1) {
                st.bad_tets_before = s.before.bad;
                st.inverted_before = s.before.inverted;
            }
            after = s.after;
            if (!s.region.empty()) {
                changed = true;
                changed_handle.resize(mesh.tet_capacity(), 0);
                created_handle.resize(mesh.tet_capacity(), 0);
                for (size_t k = 0; k < s.region.new_tets.size(); ++k) {
                    changed_handle[s.region.new_tets[k]] = 1;
                    if (s.region.new_created[k]) created_handle[s.region.new_tets[k]] = 1;
                }
                const Numbering old_numbering = std::move(numbering);
                refresh();
                if (opt.transfer_maps || t < 1.0) {
                    TransferMaps m;
                    build_transfer_maps(mesh, s.region, old_numbering, numbering, m);
                    // The rest of the move, carried to the new mesh by the
                    // vertex map (exact for unmoved vertices: they keep their
                    // targets; a new or smoothed vertex goes where the old
                    // mesh's displacement field takes it).
                    if (t < 1.0) target = retarget(m, target, moved);
                    if (opt.transfer_maps) maps = compose_transfer_maps(maps, m);
                }
            } else {
                for (size_t i = 0; i < data.points.size(); ++i) data.points[i] = mesh.point(vertex_handle[i]);
            }
            if (t >= 1.0) break;
        }
        {
            PhaseTimer output(st.times.output);
            st.bad_tets_after = after.bad;
            st.inverted_after = after.inverted;
            st.min_dihedral = after.min_dihedral;
            st.max_dihedral = after.max_dihedral;
            st.domain_volume = after.volume;
            if (opt.check_each_step && after.inverted == 0) {
                // (Inverted tets left by the cap are reported by the status.)
                const CheckReport rep = check_mesh(mesh);
                if (!rep.ok()) throw std::logic_error("dynamic step left an invalid mesh: " + rep.problems.front());
            }
            res.changed_tets.assign(data.tets.size(), 0);
            if (changed) {
                double vol = 0.0, vol_topo = 0.0;
                for (TetId t = 0; t < mesh.tet_capacity(); ++t) {
                    if (!mesh.tet_alive(t) || t >= static_cast<TetId>(changed_handle.size()) || !changed_handle[t]) continue;
                    res.changed_tets[numbering.tet_index[t]] = 1;
                    const double v = std::abs(mesh.volume(t));
                    vol += v;
                    if (created_handle[t]) vol_topo += v;
                    ++st.tets_changed;
                }
                if (after.volume > 0) {
                    st.remeshed_volume = vol / after.volume;
                    st.remeshed_volume_topological = vol_topo / after.volume;
                }
            }
            // Maps that were not asked for are left empty, not "identity": a
            // caller cannot mistake them for a 1:1 numbering.
            if (opt.transfer_maps) res.transfer = std::move(maps);
            else res.transfer = TransferMaps{}, res.transfer.identity = !changed;
            cumulative += st.remeshed_volume;
            cumulative_topological += st.remeshed_volume_topological;
            st.cumulative_remeshed_volume = cumulative;
            st.cumulative_remeshed_volume_topological = cumulative_topological;
            st.tets = mesh.num_tets();
            st.vertices = mesh.num_vertices();
            st.repair_work = step_work;
            res.status = after.inverted > 0 ? StepStatus::inverted_input
                         : after.bad > 0    ? StepStatus::bounds_not_met
                         : !changed         ? StepStatus::unchanged
                                            : StepStatus::repaired;
            res.mesh = data;
            res.fixed = fixed;
        }
        st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (st.bad_tets_before > 0 || st.substeps > 1) {
            std::ostringstream m;
            m << "step " << st.step << ": " << st.bad_tets_before << " bad tets -> " << after.bad << " in "
              << st.substeps << " sub-step" << (st.substeps > 1 ? "s" : "") << ", remeshed "
              << 100.0 * st.remeshed_volume << "% (" << step_status_name(res.status) << ")";
            if (after.inverted > 0) m << ", " << after.inverted << " inverted tets left";
            log.info(m.str());
        }
        return res;
    }

    /// Targets on the new numbering: each new vertex's position plus the
    /// old mesh's remaining displacement (target - moved) at it.
    std::vector<Vec3> retarget(const TransferMaps& m, const std::vector<Vec3>& target, const std::vector<Vec3>& moved) const {
        std::vector<Vec3> remaining(target.size());
        for (size_t i = 0; i < target.size(); ++i) remaining[i] = target[i] - moved[i];
        const std::vector<Vec3> carried = transfer_vertex_field(m, remaining);
        std::vector<Vec3> out(data.points.size());
        for (size_t i = 0; i < out.size(); ++i) out[i] = data.points[i] + carried[i];
        return out;
    }
};

DynamicMesher::DynamicMesher(const MeshData& mesh, DynamicOptions options, Logger logger)
    : m_impl(std::make_unique<Impl>(mesh, std::move(options), std::move(logger))) {}
DynamicMesher::~DynamicMesher() = default;
DynamicMesher::DynamicMesher(DynamicMesher&&) noexcept = default;
DynamicMesher& DynamicMesher::operator=(DynamicMesher&&) noexcept = default;

StepResult DynamicMesher::step(const std::vector<Vec3>& positions) {
    Impl& I = *m_impl;
    if (positions.size() != I.vertex_handle.size())
        throw OptionError("DynamicMesher::step: expected " + std::to_string(I.vertex_handle.size()) +
                          " positions, got " + std::to_string(positions.size()));
    for (size_t i = 0; i < positions.size(); ++i)
        if (!positions[i].allFinite())
            throw OptionError("DynamicMesher::step: position of vertex " + std::to_string(i) + " is not finite");
    return I.run_step(&positions);
}

StepResult DynamicMesher::step_displacements(const std::vector<Vec3>& d) {
    Impl& I = *m_impl;
    if (d.size() != I.vertex_handle.size())
        throw OptionError("DynamicMesher::step_displacements: expected " + std::to_string(I.vertex_handle.size()) +
                          " displacements, got " + std::to_string(d.size()));
    std::vector<Vec3> p(d.size());
    for (size_t i = 0; i < d.size(); ++i) p[i] = I.data.points[i] + d[i];
    return step(p);
}

StepResult DynamicMesher::improve() { return m_impl->run_step(nullptr); }

void DynamicMesher::set_fixed(int vertex, bool f) {
    Impl& I = *m_impl;
    if (vertex < 0 || vertex >= static_cast<int>(I.vertex_handle.size()))
        throw OptionError("DynamicMesher::set_fixed: vertex " + std::to_string(vertex) + " out of range");
    I.mesh.set_fixed(I.vertex_handle[vertex], f);
    I.fixed[vertex] = f ? 1 : 0;
}

void DynamicMesher::set_fixed(const std::vector<std::uint8_t>& f) {
    Impl& I = *m_impl;
    if (f.size() != I.vertex_handle.size())
        throw OptionError("DynamicMesher::set_fixed: expected " + std::to_string(I.vertex_handle.size()) +
                          " flags, got " + std::to_string(f.size()));
    for (size_t i = 0; i < f.size(); ++i) set_fixed(static_cast<int>(i), f[i] != 0);
}

const MeshData& DynamicMesher::mesh() const { return m_impl->data; }
const std::vector<std::uint8_t>& DynamicMesher::fixed() const { return m_impl->fixed; }
const DynamicOptions& DynamicMesher::options() const { return m_impl->opt; }
double DynamicMesher::cumulative_remeshed_volume(bool including_smoothing) const {
    return including_smoothing ? m_impl->cumulative : m_impl->cumulative_topological;
}

}  // namespace remesh

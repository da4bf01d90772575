// Static improvement schedule (reference §4.3-4.4, Listing 4.5): nested
// passes of increasing aggression — smoothing, topological, then contraction
// and insertion on the worst tets — judged by the seven thresholded means of
// Table 4.1 and the worst quality.
#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/mesh_quality.hpp>
#include <remesh/parallel.hpp>

#include "core/parallel_util.hpp"
#include "ops/operation.hpp"
#include "passes/contraction_pass.hpp"
#include "passes/pass_settings.hpp"
#include "passes/size_control.hpp"
#include "passes/smoothing_pass.hpp"
#include "passes/speculative_rounds.hpp"
#include "passes/surface_reference.hpp"
#include "passes/topological_pass.hpp"
#include "passes/vertex_insertion.hpp"
#include "schedule/goal_region.hpp"
#include "schedule/improve_hooks.hpp"
#include "schedule/seeded_renumbering.hpp"
#include "size/size_limits.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <unordered_set>
#include <iomanip>
#include <sstream>

namespace remesh {

namespace {

using Clock = std::chrono::steady_clock;


bool goal_requested(const ImproveOptions& o) { return o.min_angle_goal > 0 || o.max_angle_goal < 180; }

bool goal_met(const ImproveOptions& o, const QualitySummary& s) {
    return goal_requested(o) && s.min_dihedral_deg >= o.min_angle_goal && s.max_dihedral_deg <= o.max_angle_goal;
}

double worst_of(const QualitySummary& s, Measure m) {
    switch (m) {
        case Measure::min_sine: return s.worst_min_sine;
        case Measure::biased_min_sine: return s.worst_biased_min_sine;
        case Measure::volume_length: return s.worst_volume_length;
        case Measure::radius_ratio: return s.worst_radius_ratio;
        default: return s.worst_sqrt_radius_ratio;
    }
}

// §4.3: a pass succeeds if a thresholded mean improves by >= 1e-4 or the
// worst quality improves. The reference counts any improvement of the worst
// tet; smoothing then "succeeds" forever by nudging it by 1e-12 and the
// aggressive passes never run, so we ask the worst quality to rise by 1e-5 too.
constexpr double kMeanGain = 1e-4, kWorstGain = 1e-5;
// Deviations for speed (§5.2: most of the gain comes early): a chain of
// successful smoothing passes is cut after kSmoothingChain (see run()), and
// cavity improvement abandons hopeless insertions (InsertionOptions::
// abandon_ratio). Both apply to meshes of at least kFastScheduleMinTets tets
// only: on smaller ones a pass costs milliseconds, and their last degrees come
// from the full schedule (docs/performance.md, "Schedule deviations").
constexpr int kSmoothingChain = 3;
constexpr long kFastScheduleMinTets = 2000;
// Cavity improvement's attempts (Listing 3.2: 8) are halved on meshes of at
// least kLargeMeshTets, where an insertion pass costs seconds: the time saved
// outweighs the few degrees lost there, while below that size the lost
// degrees are larger than the time saved (docs/performance.md, "Schedule
// deviations").
constexpr long kLargeMeshTets = 20000;
constexpr int kLargeMeshCavityAttempts = 4;
// Hausdorff mode: smoothing may move a free boundary vertex off the
// volume-preserving plane only if its star has a tet within this margin (in
// quality units; 0.05 is about 3° of min sine) of the mesh's worst. Free
// moves everywhere drift the surface outward, where the tets are taller, and
// changed the volume by 0.2-0.5 % at ε = 1e-3; in the plane everywhere, the
// tets that need a vertex moved off it to be repaired stayed stuck (octopus
// ended at 5.7° against 11.4° exact). docs/performance.md has the figures.
constexpr double kFreeBoundaryMargin = 0.05;

// The indicators a pass is judged by (§4.3): the thresholded means and the
// worst quality.
struct Progress {
    std::array<double, 7> means{};
    double worst = 0.0;
};

Progress progress_of(const QualitySummary& s) {
    Progress p;
    p.means = s.thresholded_means;
    p.worst = worst_of(s, s.measure);
    return p;
}

bool pass_succeeded(const Progress& before, const Progress& after) {
    if (after.worst >= before.worst + kWorstGain) return true;
    for (size_t i = 0; i < before.means.size(); ++i)
        if (after.means[i] >= before.means[i] + kMeanGain) return true;
    return false;
}

// The size limits widened to [s/F, F·l] for one scope (the desperation
// pass, ImproveTuning::size_relaxation), restored on leaving it. Null or
// F = 1: nothing.
class RelaxedLimits {
public:
    RelaxedLimits(SizeLimits* limits, double factor) : m_limits(factor > 1 ? limits : nullptr) {
        if (!m_limits) return;
        m_s = m_limits->shortest;
        m_l = m_limits->longest;
        m_limits->shortest = m_s / factor;
        m_limits->longest = m_l * factor;
    }
    ~RelaxedLimits() {
        if (!m_limits) return;
        m_limits->shortest = m_s;
        m_limits->longest = m_l;
    }
    RelaxedLimits(const RelaxedLimits&) = delete;
    RelaxedLimits& operator=(const RelaxedLimits&) = delete;

private:
    SizeLimits* m_limits;
    double m_s = 0, m_l = 0;
};

class Schedule {
public:
    Schedule(TetMesh& mesh, const ImproveOptions& o, const Logger& log, const ProgressCallback& progress,
             const ImproveHooks& hooks = {})
        : m_mesh(mesh), m_opt(o), m_log(log), m_progress(progress), m_start(Clock::now()) {
        m_exempt = hooks.exempt_from_goal;
        m_speculative = uses_speculative_rounds(o.parallel.scheduling, mesh.num_tets(), o.parallel.speculative_min_tets);
        if (m_speculative)
            m_log.info("global passes as speculative rounds (" + std::to_string(mesh.num_tets()) +
                       " tets; same output for any thread count)");
        const BoundaryOptions boundary = effective_boundary(o.boundary);
        m_ctx = operation_context(o.quality, boundary, o.parallel.threads);
        m_ctx.stats = &m_stats;
        m_ctx.logger = &m_log;
        m_ctx.stop = [this] { return stop_within_pass(); };
        m_ctx.accept = hooks.accept;  // improve_hooks.hpp (none from improve_mesh)
        if (boundary.mode == BoundaryMode::hausdorff) {
            // The input surface's AABB tree, once per run; every boundary
            // change is tested against it (ops/surface_bound.hpp).
            m_surface.emplace(mesh, boundary, o.parallel.threads);
            m_ctx.surface_bound = m_surface->bound();
            const SurfaceReport& start = m_surface->start();
            m_log.info("hausdorff boundary: bound " + std::to_string(start.bound) + " (diagonal " +
                       std::to_string(start.diagonal) + "), " + std::to_string(start.feature_edges) +
                       " feature edges, " + std::to_string(start.corner_vertices) + " corners");
        }
        m_passes = pass_settings(boundary, o.operations);
        m_passes.smooth.min_accepted_gain = 1e-7;  // far below the §4.3 success thresholds
        if (goal_requested(o) && !o.advanced.smooth_past_goal)  // a star that meets the goals is smooth enough
            m_passes.smooth.sufficient_objective = goal_sufficient_quality(o.quality, o.min_angle_goal, o.max_angle_goal);
        m_passes.contract.smoothing = m_passes.insert.smoothing = m_passes.smooth;
        m_smoother = SmoothingPass(m_passes.smooth);
        m_smoother.remember_converged(true);
        m_abandon_ratio = m_passes.insert.abandon_ratio;
        m_attempts = m_passes.insert.improve_attempts;
        // Size control (ch. 6): ℓ, s, l; the limits apply to every operation.
        // Anisotropy (ch. 7): edge lengths are measured in isotropic space;
        // with a tensor and no size target, size control runs with ℓ = the
        // median physical input edge length (Fig. 7.1 passes its meshes
        // through size control and quality improvement).
        m_tensor_sizes = o.quality.tensor && o.advanced.tensor_size_control && !o.sizes.active();
        if (o.sizes.active() || m_tensor_sizes) {
            SizeField field = o.sizes.field;
            if (o.sizes.keep_input) {
                const double median = median_edge_length(mesh, o.quality.tensor);
                if (!(median > 0)) throw OptionError("keep-sizes: the mesh has no edge of positive length");
                field = SizeField::constant(median);
                field.set_description(std::string("median input edge length ") +
                                      (o.quality.tensor ? "(isotropic space) " : "") + std::to_string(median));
            } else if (m_tensor_sizes) {
                const double median = median_edge_length(mesh);
                if (!(median > 0)) throw OptionError("tensor size control: the mesh has no edge of positive length");
                field = SizeField::constant(median);
                field.set_description("median physical input edge length " + std::to_string(median) +
                                      " (isotropic space, tensor " + o.quality.tensor.description() + ")");
            }
            const double s = o.sizes.shortest != 0 ? o.sizes.shortest : o.sizes.keep_input ? 1.0 : 0.5;
            const double l = o.sizes.longest != 0 ? o.sizes.longest : o.sizes.keep_input ? 2.5 : 1.5;
            m_limits.emplace(field, s, l, o.quality.tensor);
            m_ctx.size_limits = &*m_limits;
            m_relaxation = o.advanced.size_relaxation != 0 ? o.advanced.size_relaxation : o.sizes.keep_input ? 3.0 : 1.0;
        }
    }

    ImproveResult run() {
        ImproveResult r;
        r.before = summarize_quality(m_mesh, m_opt.quality, m_opt.parallel.threads);
        set_current(r.before);
        m_best = progress();
        m_origin = m_best;
        if (m_limits) {
            r.size.active = true;
            r.size.field = m_limits->field.description();
            r.size.shortest = m_limits->shortest;
            r.size.longest = m_limits->longest;
            r.size.before = summarize_edge_lengths(m_mesh, m_limits->field, m_limits->shortest, m_limits->longest, m_limits->tensor);
            r.size.after_phase = r.size.before;
            if ((m_opt.sizes.field || m_tensor_sizes) && m_opt.advanced.size_control_phase) run_size_phase(r);
        }
        if (goal_reached(m_current)) return finish(r, r.size.phase_ran ? "goal met" : "goal met by the input");
        std::string why = main_loop(r);
        if (why.empty() && escape_wanted()) why = resize_escape(r);
        if (why.empty()) why = stop_reason();
        return finish(r, why.empty() ? m_plateau_reason : why);
    }

private:
    // Listing 4.5: the initial passes, then the rounds. Returns the stop
    // reason for a goal, the time limit or a cancellation; "" if the rounds
    // ended by themselves (failures or the round limit, m_plateau_reason).
    std::string main_loop(ImproveResult& r) {
        // Lines 1-3: the easy repairs, once each over the whole mesh.
        refresh_goal_focus();
        run_pass(r, Pass::smoothing, std::nullopt);
        run_pass(r, Pass::topological, std::nullopt);
        run_pass(r, Pass::contraction, std::nullopt);
        int failed = 0, smoothing_chain = 0;
        for (int round = 0; round < m_opt.advanced.max_rounds && failed < m_opt.advanced.max_failed_rounds; ++round) {
            if (auto why = stop_reason(); !why.empty()) return why;
            refresh_goal_focus();
            // Progress is measured against the best value each indicator has
            // reached so far, not against the start of the round: thresholded
            // means can fall and rise again (smoothing trades good tets for the
            // worst), and such an oscillation must not count as progress forever.
            const Progress start = m_best;
            auto improved = [&] { return pass_succeeded(start, progress()); };
            // Whether the iteration counts against the failure limit: a
            // success that moves the means by less than min_relative_gain of
            // their rise so far still continues the loop, but does not reset
            // the count (§5.2).
            auto productive = [&] { return productive_since(start); };
            // A chain of successful smoothing passes is cut after
            // kSmoothingChain: its tail gains ~0.01° per pass (Gauss-Seidel
            // converging), while the topological and insertion passes that
            // follow make the real jumps and the loop returns to smoothing.
            const bool chain_cut = smoothing_chain >= kSmoothingChain && m_current.tets >= kFastScheduleMinTets;
            if (!chain_cut && run_pass(r, Pass::smoothing, std::nullopt) && improved()) {
                if (productive()) failed = 0;
                ++smoothing_chain;
                continue;
            }
            smoothing_chain = 0;
            if (run_pass(r, Pass::topological, std::nullopt) && improved()) {
                if (productive()) failed = 0;
                continue;
            }
            // Contraction and insertion on the worst tets; once (failed == 1) on
            // every tet with an angle below 40 or above 140 degrees: the desperation pass.
            // On meshes of kFastScheduleMinTets or more, once per run: there it
            // costs ~15 ordinary rounds (bunny_q: 50 s for 7 M attempts), and
            // after the first its repeats gain ~0.1-0.5° each (§5.2).
            const bool desperate =
                failed == 1 && (m_current.tets < kFastScheduleMinTets || m_desperation_passes == 0);
            if (desperate) ++m_desperation_passes;
            {
                const RelaxedLimits relaxed(desperate && m_limits ? &*m_limits : nullptr, m_relaxation);
                run_pass(r, Pass::contraction, target_tets(desperate));
                run_pass(r, Pass::insertion, target_tets(desperate));
            }
            failed = productive() ? 0 : failed + 1;
            if (m_goal_focus && failed >= m_opt.advanced.max_failed_rounds && m_focus_rings < kMaxFocusRings) {
                // The focused passes stalled: what blocks the tets that miss
                // the goal is usually a neighbour that meets it (smoothing's
                // active set, a flip's other tets). The focus widens by a
                // ring of tets, each width with its own failure budget,
                // before the whole mesh is worked on.
                ++m_focus_rings;
                failed = 0;
                m_log.info("goal-focused passes stalled: focus widened to " + std::to_string(m_focus_rings) +
                           (m_focus_rings == 1 ? " ring" : " rings") + " around the tets that miss the goal");
            } else if (m_goal_focus && failed >= m_opt.advanced.max_failed_rounds) {
                // The focused passes stalled: the goal needs more of the
                // mesh than the tets that miss it. The
                // whole-mesh schedule takes over with its own failure
                // budget (and desperation pass).
                m_goal_focus = false;
                failed = 0;
                m_desperation_passes = 0;
                m_log.info("goal-focused passes stalled: whole-mesh passes from here");
            }
        }
        if (auto why = stop_reason(); !why.empty()) return why;
        m_plateau_reason = failed >= m_opt.advanced.max_failed_rounds ? "no progress in " + std::to_string(failed) + " rounds"
                                                             : std::string("round limit reached");
        return {};
    }

    // The resize escape (ImproveTuning::resize_escape) applies: the rounds
    // stalled with a tet outside Listing 4.5's 40°-140° on a small mesh whose
    // worst tet the boundary does not pin, and no size limits of the user's.
    bool escape_wanted() const {
        if (!m_opt.advanced.resize_escape || m_limits || m_current.tets > m_opt.advanced.resize_escape_max_tets) return false;
        if (m_current.min_dihedral_deg >= 40.0 && m_current.max_dihedral_deg <= 140.0) return false;
        return worst_of(m_current, m_opt.quality.measure) >= thresholded_mean_thresholds(m_opt.quality.measure)[4];
    }

    // A plateau of the hill climbing is a local optimum, and the worst tets
    // of such plateaus sit where edge lengths jump (rand2: edges from 0.04 to
    // 1.4 of the box). Restart from the plateau mesh regularized by size
    // control (§6.3: ideal length = its median edge, range [0.5, 2], the
    // limits kept through the new rounds), and keep the result only if its
    // worst tet is better; otherwise the plateau mesh is restored bit for bit.
    std::string resize_escape(ImproveResult& r) {
        const TetMesh plateau = m_mesh;
        const QualitySummary plateau_quality = m_current;
        const std::optional<QualitySummary> phase_end = m_phase_end;
        const bool resized = m_resized;
        const double median = median_edge_length(m_mesh, m_opt.quality.tensor);
        if (!(median > 0)) return {};
        SizeField field = SizeField::constant(median);
        field.set_description("resize escape: median edge length " + std::to_string(median));
        m_log.info("plateau at " + std::to_string(m_current.min_dihedral_deg) + "-" +
                   std::to_string(m_current.max_dihedral_deg) + " deg: resize escape (" + field.description() + ")");
        m_limits.emplace(field, 0.5, 2.0, m_opt.quality.tensor);
        m_ctx.size_limits = &*m_limits;
        m_failed_insertions.clear();  // the limits change what insertion can do
        m_desperation_passes = 0;     // a restart
        ImproveResult scratch;         // the size summary of the escape is not the user's
        const size_t first = r.passes.size();
        run_size_phase(scratch);
        for (PassRecord& p : scratch.passes) r.passes.push_back(std::move(p));
        std::string why = main_loop(r);
        // The trial's records are named as such: its size phase may lower the
        // quality (kept only if the end is better than the plateau).
        for (size_t i = first; i < r.passes.size(); ++i) r.passes[i].name = "escape " + r.passes[i].name;
        m_ctx.size_limits = nullptr;
        m_limits.reset();
        m_phase_end = phase_end;
        m_resized = resized;
        const bool better = worst_of(m_current, m_opt.quality.measure) > worst_of(plateau_quality, m_opt.quality.measure);
        if (!better) {
            m_mesh = plateau;
            set_current(plateau_quality);
        }
        r.resize_escape = better ? "kept" : "discarded";
        report_pass(r, better ? "resize escape kept" : "resize escape discarded", better, "");
        return why;
    }

    double elapsed() const { return std::chrono::duration<double>(Clock::now() - m_start).count(); }

    // OpContext::stop: a pass over a large mesh takes many seconds, so the
    // time limit and the caller's cancel are honoured inside it too; the
    // caller's callback hears of the running pass about twice a second.
    bool stop_within_pass() {
        const double now = elapsed();
        if (m_opt.time_limit > 0 && now >= m_opt.time_limit) return true;
        if (m_progress && !m_cancelled && now - m_last_poll >= 0.5) {
            m_last_poll = now;
            std::ostringstream status;
            status << std::fixed << std::setprecision(2) << m_running_pass << " pass: running, " << now << " s";
            if (!m_progress("improve", -1.0, status.str())) m_cancelled = true;
        }
        return m_cancelled;
    }

    std::string stop_reason() const {
        if (goal_reached(m_current)) return "goal met";
        if (m_opt.time_limit > 0 && elapsed() >= m_opt.time_limit) return "time limit reached";
        if (m_cancelled) return "cancelled by the caller";
        return {};
    }

    // The size-control phase (§6.3) before the schedule. Its passes are
    // recorded like the others but may lower the quality (not regressions).
    void run_size_phase(ImproveResult& r) {
        const auto t0 = Clock::now();
        SizeControlSettings st;
        st.passes = m_passes;
        st.max_rounds = m_opt.advanced.size_max_rounds;
        st.stop = [this] {
            return m_cancelled || (m_opt.time_limit > 0 && elapsed() >= m_opt.time_limit);
        };
        st.after_pass = [this, &r](const std::string& name, long successes) {
            check_after(name);
            m_current = summarize_quality(m_mesh, m_opt.quality, m_opt.parallel.threads);
            report_pass(r, name, successes > 0, std::to_string(successes) + " changes, ");
        };
        const SizeControlResult res = run_size_control(m_mesh, *m_limits, st, m_ctx);
        r.size.phase_ran = res.ran;
        r.size.phase_rounds = res.rounds;
        r.size.phase_contractions = res.contractions;
        r.size.phase_insertions = res.insertions;
        r.size.phase_equalized = res.equalized;
        r.size.phase_stop_reason = res.stop_reason;
        r.size.phase_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        r.size.after_phase = summarize_edge_lengths(m_mesh, m_limits->field, m_limits->shortest, m_limits->longest, m_limits->tensor);
        m_resized = res.contractions + res.insertions + res.equalized > 0;
        // The schedule judges progress from here on.
        set_current(summarize_quality(m_mesh, m_opt.quality, m_opt.parallel.threads));
        m_best = progress();
        m_origin = m_best;
        m_phase_end = m_current;
    }

    enum class Pass { smoothing, topological, contraction, insertion };

    static const char* pass_name(Pass p) {
        switch (p) {
            case Pass::smoothing: return "smoothing";
            case Pass::topological: return "topological";
            case Pass::contraction: return "contraction";
            default: return "insertion";
        }
    }

    bool enabled(Pass p) const {
        switch (p) {
            case Pass::smoothing: return m_opt.operations.smoothing;
            case Pass::topological:
                return m_opt.operations.any_topological();
            case Pass::contraction: return m_opt.operations.contraction;
            default: return m_opt.operations.insertion;
        }
    }

    // The worst worst_fraction of tets, or (desperate) every tet with a
    // dihedral angle below 40 or above 140 degrees (Listing 4.5) — among those
    // whose quality is below desperation_cap(). On curved domains, whose
    // worst tets are pinned by the surface, most tets fail the angle test, and
    // inserting into all of them doubled the mesh in one pass for nothing
    // (octopus: 1343 → 2936 tets, then → 5119, worst angle unchanged).
    // The qualities come from the whole-mesh parallel loop and the list is
    // sorted by (quality, handle), a strict total order: the same list for
    // any thread count (outputs must not depend on it).
    // Focused on an angle goal (m_goal_focus): the tets that miss it, worst
    // first, at most as many as the worst fraction unless desperate.
    std::vector<TetId> target_tets(bool desperate) const {
        const std::vector<double> quality = tet_qualities(m_mesh, m_opt.quality, m_opt.parallel.threads);
        if (m_goal_focus) {
            std::vector<std::pair<double, TetId>> q;
            for (TetId t : focus_tets()) q.emplace_back(quality[static_cast<std::size_t>(t)], t);
            std::sort(q.begin(), q.end());
            size_t n = q.size();
            if (!desperate) n = std::min(n, static_cast<size_t>(std::ceil(m_opt.advanced.worst_fraction * m_mesh.num_tets())));
            std::vector<TetId> k(n);
            for (size_t i = 0; i < n; ++i) k[i] = q[i].second;
            return k;
        }
        std::vector<std::pair<double, TetId>> q;
        q.reserve(m_mesh.num_tets());
        const double lo = 40.0 * M_PI / 180.0, hi = 140.0 * M_PI / 180.0;
        const double cap = desperation_cap();
        for (TetId t = 0; t < m_mesh.tet_capacity(); ++t) {
            if (!m_mesh.tet_alive(t)) continue;
            const double qt = quality[static_cast<std::size_t>(t)];
            if (desperate) {
                if (qt >= cap) continue;
                const auto& v = m_mesh.tet(t);
                auto ang = dihedral_angles(m_opt.quality, m_mesh.point(v[0]), m_mesh.point(v[1]), m_mesh.point(v[2]),
                                           m_mesh.point(v[3]));
                const auto [mn, mx] = std::minmax_element(ang.begin(), ang.end());
                if (*mn >= lo && *mx <= hi) continue;
            }
            q.emplace_back(qt, t);
        }
        par::sort(q, std::less<>(), resolve_threads(m_opt.parallel.threads));
        size_t n = q.size();
        if (!desperate) n = std::max<size_t>(1, static_cast<size_t>(std::ceil(m_opt.advanced.worst_fraction * m_mesh.num_tets())));
        n = std::min(n, q.size());
        std::vector<TetId> k(n);
        for (size_t i = 0; i < n; ++i) k[i] = q[i].second;
        return k;
    }

    // Quality cap of the desperation pass: only tets below the first
    // threshold of Table 4.1 above the worst, while the worst tet is below the
    // fifth threshold (25° for the sine measures) — a curved domain whose
    // worst tets the surface pins — and on meshes of kFastScheduleMinTets or
    // more at any worst; otherwise none (+inf), as in Listing 4.5. On large
    // curved meshes whose worst is above 25° most tets fail the 40°-140° test:
    // fandisk's pass took 9784 of 24,220 tets and 24 of its 61 s, spot's
    // 12,690 tets and 31 of 72 s; capped, 5353 and 7396 tets, and both ended
    // better or equal (31.19° / 28.67° vs 31.46° / 26.60°; docs/performance.md).
    double desperation_cap() const {
        const double worst = worst_of(m_current, m_opt.quality.measure);
        const auto x = thresholded_mean_thresholds(m_opt.quality.measure);
        if (worst >= x[4] && m_current.tets < kFastScheduleMinTets) return INFINITY;
        for (double xi : x)
            if (xi > worst) return xi;
        return INFINITY;
    }

    // "The whole mesh" for a pass: every tet whose quality is below the highest
    // threshold of Table 4.1. Tets above it cannot move any of the success
    // measures (§4.3: thresholded means cap them, the worst is below), so a
    // pass that only touched them could never count as progress. This is the
    // main saving over visiting every tet each pass, as Listing 4.5 does.
    // Focused on an angle goal (m_goal_focus): the tets that miss it (their
    // vertices' stars are what smoothing judges anyway).
    std::vector<TetId> improvable_tets() const {
        if (m_goal_focus) return focus_tets();
        const double cap = thresholded_mean_thresholds(m_opt.quality.measure).back();
        const std::vector<double> quality = tet_qualities(m_mesh, m_opt.quality, m_opt.parallel.threads);  // whole mesh, in parallel
        std::vector<TetId> k;
        for (TetId t = 0; t < m_mesh.tet_capacity(); ++t)
            if (m_mesh.tet_alive(t) && quality[static_cast<std::size_t>(t)] < cap) k.push_back(t);
        return k;
    }

    // Focusing pays while few tets miss the goal (TetGen's and Gmsh's results
    // as goals on cube10k, bar_delaunay: 2-3 %) and still with a fifth of
    // them (TetGen's result on fandisk_delaunay, 22 %: 3.1 s instead of
    // 5.4 s); once more than a quarter of the mesh misses it (an ambitious
    // goal: cube1k to 50°/110°, 72 %), the focused passes cover much of the
    // mesh and, run first, only add to the whole-mesh ones (23 s instead of
    // 4.3 s, measured with their vertex neighbours included).
    void refresh_goal_focus() {
        if (m_goal_focus && 4 * static_cast<long>(goal_missing().size()) > m_mesh.num_tets()) m_goal_focus = false;
    }

    // The goal-focused passes' tets: those that miss the goal (exempt ones
    // included) and every tet within m_focus_rings vertex rings of them, in
    // ascending order.
    std::vector<TetId> focus_tets() const {
        std::vector<TetId> tets = goal_missing(true);
        if (m_focus_rings == 0) return tets;
        std::vector<char> in(static_cast<std::size_t>(m_mesh.tet_capacity()), 0);
        for (TetId t : tets) in[static_cast<std::size_t>(t)] = 1;
        // Each vertex's star is walked once, not once per tet holding it.
        std::vector<char> walked(static_cast<std::size_t>(m_mesh.vertex_capacity()), 0);
        std::vector<TetId> star, ring = tets;
        for (int k = 0; k < m_focus_rings; ++k) {
            std::vector<TetId> next;
            for (TetId t : ring)
                for (VertexId v : m_mesh.tet(t)) {
                    if (walked[static_cast<std::size_t>(v)]) continue;
                    walked[static_cast<std::size_t>(v)] = 1;
                    m_mesh.vertex_star(v, star);
                    for (TetId u : star)
                        if (!in[static_cast<std::size_t>(u)]) {
                            in[static_cast<std::size_t>(u)] = 1;
                            next.push_back(u);
                        }
                }
            tets.insert(tets.end(), next.begin(), next.end());
            ring = std::move(next);
        }
        std::sort(tets.begin(), tets.end());
        return tets;
    }

    // The tets that miss the angle goal, without the exempt ones unless
    // `with_exempt`. The focused passes still target those: an exempt tet
    // usually has vertices that may move, and left bad it caps what
    // smoothing may do to its unexempt neighbours (a 384,000-tet grid at
    // N = 2, round 1: 38 s of CPU per rank before, 14 s with them and
    // set_current's progress; the single process's whole run: 7 s).
    std::vector<TetId> goal_missing(bool with_exempt = false) const {
        std::vector<TetId> missing = tets_missing_angle_goal(m_mesh, m_opt.quality, m_opt.min_angle_goal,
                                                             m_opt.max_angle_goal, m_opt.parallel.threads);
        if (m_exempt && !with_exempt)
            missing.erase(std::remove_if(missing.begin(), missing.end(), [&](TetId t) { return m_exempt(m_mesh, t); }),
                          missing.end());
        return missing;
    }

    // The goal is met when no tet misses it, exempt tets aside
    // (ImproveHooks::exempt_from_goal); `s` summarizes the current mesh, and
    // only when it misses the goal do the exempt tets need a scan.
    bool goal_reached(const QualitySummary& s) const {
        if (goal_met(m_opt, s)) return true;
        return m_exempt && goal_requested(m_opt) && goal_missing().empty();
    }

    Progress progress() const { return m_exempt && goal_requested(m_opt) ? m_unexempt : progress_of(m_current); }

    // m_current := s; with exempt tets (ImproveHooks::exempt_from_goal) and
    // a goal, the progress indicators of the other tets too: those are what
    // the passes are judged by. A distributed part's band at its frozen
    // interfaces holds its worst tets, which never rise; judged with them,
    // the goal-focused rounds looked stalled, and the whole-part schedule
    // that took over spent its rounds on the band.
    void set_current(const QualitySummary& s) {
        m_current = s;
        if (!m_exempt || !goal_requested(m_opt)) return;
        const std::vector<double> quality = tet_qualities(m_mesh, m_opt.quality, m_opt.parallel.threads);
        std::vector<double> kept;
        kept.reserve(quality.size());
        for (TetId t = 0; t < m_mesh.tet_capacity(); ++t)
            if (m_mesh.tet_alive(t) && !m_exempt(m_mesh, t)) kept.push_back(quality[static_cast<std::size_t>(t)]);
        if (kept.empty()) {
            m_unexempt = progress_of(s);
            return;
        }
        const auto thresholds = thresholded_mean_thresholds(m_opt.quality.measure);
        for (std::size_t i = 0; i < m_unexempt.means.size(); ++i) m_unexempt.means[i] = thresholded_mean(kept, thresholds[i]);
        m_unexempt.worst = *std::min_element(kept.begin(), kept.end());
    }

    // Listing 4.5's success test, with §5.2's relative floor on the means
    // (ImproveTuning::min_relative_gain): the worst quality rising always
    // counts; otherwise the means must rise by the absolute 1e-4 of Table
    // 4.1 and, summed, by min_relative_gain of their total rise since the input.
    bool productive_since(const Progress& start) const {
        const Progress now = progress();
        if (!pass_succeeded(start, now)) return false;
        // Like the other speed deviations, only on meshes of kFastScheduleMinTets
        // or more: small ones are fast anyway, and their late rounds still
        // find degrees (octopus: 9.88° at the relative floor, 11.36° without).
        const double rho = m_current.tets >= kFastScheduleMinTets ? m_opt.advanced.min_relative_gain : 0.0;
        if (now.worst >= start.worst + std::max(kWorstGain, rho * (start.worst - m_origin.worst))) return true;
        double gain = 0.0, total = 0.0;
        for (size_t i = 0; i < now.means.size(); ++i) {
            gain += std::max(0.0, now.means[i] - start.means[i]);
            total += std::max(0.0, start.means[i] - m_origin.means[i]);
        }
        return gain >= rho * total;
    }

    // m_best: elementwise best thresholded means and worst quality so far.
    void record_best() {
        const Progress now = progress();
        for (size_t i = 0; i < m_best.means.size(); ++i) m_best.means[i] = std::max(m_best.means[i], now.means[i]);
        m_best.worst = std::max(m_best.worst, now.worst);
    }

    // Hash of a tet's neighbourhood: its vertices and those of its face
    // neighbours, ids and coordinate bits. Equal hash = nothing nearby moved
    // (smoothing ignores gains below min_accepted_gain, so converged regions
    // keep their coordinates exactly).
    std::uint64_t neighbourhood_signature(TetId t) const {
        VertexId ids[8];
        int n = 0;
        auto add = [&](VertexId v) {
            for (int i = 0; i < n; ++i)
                if (ids[i] == v) return;
            ids[n++] = v;
        };
        for (VertexId v : m_mesh.tet(t)) add(v);
        for (int f = 0; f < 4; ++f)
            if (TetId w = m_mesh.neighbor(t, f); w != kNone) add(m_mesh.tet(w)[m_mesh.neighbor_face(t, f)]);
        for (int i = 1; i < n; ++i)  // insertion sort: n <= 8 (std::sort here trips GCC 12's -Warray-bounds)
            for (int j = i; j > 0 && ids[j] < ids[j - 1]; --j) std::swap(ids[j], ids[j - 1]);
        std::uint64_t h = 1469598103934665603ull;
        auto mix = [&h](std::uint64_t x) { h = (h ^ x) * 1099511628211ull; };
        for (int i = 0; i < n; ++i) {
            mix(static_cast<std::uint64_t>(ids[i]));
            for (int k = 0; k < 3; ++k) {
                double c = m_mesh.point(ids[i])[k];
                std::uint64_t bits;
                std::memcpy(&bits, &c, sizeof bits);
                mix(bits);
            }
        }
        return h;
    }

    // Insertion is the costly pass (cavity improvement per attempt, §3.4.2),
    // and the worst tets are the same from one round to the next: a tet whose
    // neighbourhood is unchanged since insertion last failed there is skipped.
    void run_insertion(const std::vector<TetId>& K) {
        std::vector<TetId> todo;
        std::vector<std::pair<TetId, std::uint64_t>> tried;
        for (TetId t : K) {
            const std::uint64_t sig = neighbourhood_signature(t);
            if (m_failed_insertions.count(sig)) continue;
            todo.push_back(t);
            tried.emplace_back(t, sig);
        }
        insertion_pass(m_mesh, todo, m_passes.insert, m_ctx, spec());
        for (const auto& [t, sig] : tried)
            if (m_mesh.tet_alive(t) && neighbourhood_signature(t) == sig) m_failed_insertions.insert(sig);
    }

    // Runs one pass over K (nullopt = the whole mesh). Returns false if it did not run.
    bool run_pass(ImproveResult& r, Pass pass, std::optional<std::vector<TetId>> targets) {
        if (!enabled(pass) || !stop_reason().empty()) return false;
        const std::vector<TetId> K = targets ? std::move(*targets) : improvable_tets();
        if (K.empty()) return false;
        m_running_pass = pass_name(pass);
        // Hausdorff mode: only the vertices of tets near the mesh's worst may
        // leave the volume-preserving plane (ops/smoothing.cpp); the rest of
        // the surface keeps the volume while it smooths.
        if (m_surface) m_surface->set_free_below(worst_of(m_current, m_opt.quality.measure) + kFreeBoundaryMargin);
        switch (pass) {
            case Pass::smoothing: m_smoother.run(m_mesh, K, m_ctx, spec()); break;
            case Pass::topological: topological_pass(m_mesh, K, m_ctx, m_passes.topo, spec()); break;
            case Pass::contraction: edge_contraction_pass(m_mesh, K, m_passes.contract, m_ctx, spec()); break;
            case Pass::insertion:
                m_passes.insert.abandon_ratio = m_current.tets >= kFastScheduleMinTets ? m_abandon_ratio : 0.0;
                m_passes.insert.improve_attempts = m_current.tets >= kLargeMeshTets ? kLargeMeshCavityAttempts : m_attempts;
                run_insertion(K);
                break;
        }
        const std::string n = pass_name(pass);
        check_after(n);
        const QualitySummary before = m_current;
        const Progress progress_before = progress();
        set_current(summarize_quality(m_mesh, m_opt.quality, m_opt.parallel.threads));
        record_best();
        if (worst_of(m_current, m_opt.quality.measure) < worst_of(before, m_opt.quality.measure)) {
            ++r.quality_regressions;  // never expected: every operation only accepts improvements
            m_log.error("worst quality fell during the " + n + " pass");
        }
        report_pass(r, n, pass_succeeded(progress_before, progress()), "");
        return true;
    }

    // The consistency check after a pass, when asked for.
    void check_after(const std::string& name) const {
        if (!m_opt.check_each_pass) return;
        auto rep = check_mesh(m_mesh);
        if (!rep.ok()) throw std::logic_error("mesh invalid after " + name + " pass: " + rep.problems.front());
    }

    // Records the pass (quality from m_current), logs it and reports progress.
    void report_pass(ImproveResult& r, const std::string& name, bool success, const std::string& detail) {
        PassRecord p;
        p.name = name;
        p.elapsed = elapsed();
        p.min_dihedral = m_current.min_dihedral_deg;
        p.max_dihedral = m_current.max_dihedral_deg;
        p.worst_quality = worst_of(m_current, m_opt.quality.measure);
        p.tets = m_current.tets;
        p.success = success;
        p.thresholded_means = m_current.thresholded_means;
        p.attempts = total_attempts();
        r.passes.push_back(p);
        std::ostringstream status;
        status << std::fixed << std::setprecision(2) << name << " pass: " << detail << "dihedral " << p.min_dihedral
               << "-" << p.max_dihedral << " deg, " << p.tets << " tets, " << p.elapsed << " s";
        m_log.info(status.str());
        if (m_progress && !m_progress("improve", -1.0, status.str())) m_cancelled = true;
    }

    long total_attempts() const {
        long n = 0;
        for (const auto& c : m_stats.ops) n += c.attempts;
        return n;
    }

    ImproveResult& finish(ImproveResult& r, const std::string& why) {
        r.after = m_current;
        r.seconds = elapsed();
        r.stop_reason = why;
        if (m_opt.quality.tensor) r.tensor = m_opt.quality.tensor.description();
        // With a size-control phase the schedule's baseline is the resized mesh.
        const QualitySummary& base = m_phase_end ? *m_phase_end : r.before;
        const double w0 = worst_of(base, m_opt.quality.measure), w1 = worst_of(r.after, m_opt.quality.measure);
        r.status = goal_reached(r.after) ? ImproveStatus::goal_met
                   : m_resized ? ImproveStatus::improved
                   : (r.passes.empty() || (w1 <= w0 && base.thresholded_means == r.after.thresholded_means))
                       ? ImproveStatus::unchanged
                       : ImproveStatus::improved;
        if (m_surface) r.surface = m_surface->report(m_mesh);
        if (m_limits) {
            r.size.after = summarize_edge_lengths(m_mesh, m_limits->field, m_limits->shortest, m_limits->longest, m_limits->tensor);
            r.size.rejections = m_limits->rejections.load();
        }
        for (int k = 0; k < static_cast<int>(OpKind::count); ++k) {
            const auto& c = m_stats.ops[k];
            if (c.attempts == 0) continue;
            r.operations.push_back({op_kind_name(static_cast<OpKind>(k)), c.attempts, c.successes, c.seconds});
        }
        return r;
    }

    TetMesh& m_mesh;
    const ImproveOptions& m_opt;
    const Logger& m_log;
    const ProgressCallback& m_progress;
    Clock::time_point m_start;
    OpStatistics m_stats;
    OpContext m_ctx;
    PassSettings m_passes;  // the passes' options (pass_settings)
    SmoothingPass m_smoother;
    SpeculativeRounds m_spec;  // per-thread mesh copies of the parallel passes
    // ParallelOptions::scheduling, decided once from the starting mesh:
    // never from the thread count, so the output is the same for any.
    bool m_speculative = false;
    // The rounds for the global passes, or null (the sequential passes).
    SpeculativeRounds* spec() { return m_speculative ? &m_spec : nullptr; }
    QualitySummary m_current;
    Progress m_best;  // best progress indicators reached so far
    Progress m_origin;  // progress indicators at the start (after the size phase): min_relative_gain's baseline
    std::optional<QualitySummary> m_phase_end;  // quality right after the size-control phase
    std::optional<SizeLimits> m_limits;          // size control, if requested
    std::optional<SurfaceReference> m_surface;   // the hausdorff boundary mode's reference surface
    double m_relaxation = 1.0;                   // ImproveTuning::size_relaxation, resolved
    bool m_resized = false;                      // the size-control phase changed the mesh
    bool m_tensor_sizes = false;                 // size control implied by the tensor field
    bool m_cancelled = false;
    double m_last_poll = 0.0;        // elapsed() at the last mid-pass progress call
    std::string m_running_pass = "size control";
    std::string m_plateau_reason;  // why the rounds ended by themselves (main_loop)
    int m_desperation_passes = 0;  // desperation passes so far (once per run on large meshes)
    // Goal-driven runs cost what the goal needs: with an angle goal, the
    // passes first work on the tets that miss it (improvable_tets,
    // target_tets) instead of the whole mesh, until a round stalls
    // (main_loop). cube10k to TetGen's 17.49°/147.30°: 1.15 s (whole
    // process) with the whole-mesh passes (the first smoothing visited every
    // vertex, the contraction every edge), 0.12 s focused
    // (docs/performance.md, "Goal-driven runs").
    bool m_goal_focus = m_opt.advanced.goal_focus && goal_requested(m_opt);
    int m_focus_rings = 0;  // focus_tets: rings around the tets that miss the goal, widened on stalls
    static constexpr int kMaxFocusRings = 2;
    GoalExemption m_exempt;  // ImproveHooks::exempt_from_goal
    Progress m_unexempt;  // set_current: the progress indicators of the tets m_exempt leaves
    double m_abandon_ratio = 0.0;  // InsertionOptions' default, used on large meshes
    int m_attempts = 8;            // InsertionOptions' default, used on small meshes
    std::unordered_set<std::uint64_t> m_failed_insertions;
};

}  // namespace

void validate_improve_options(const ImproveOptions& o) {
    validate_quality_options(o.quality);
    validate_boundary_options(o.boundary);
    validate_size_options(o.sizes, o.quality.tensor && o.advanced.tensor_size_control);
    validate_parallel_options(o.parallel);
    if (!(o.min_angle_goal >= 0 && o.min_angle_goal < 70.5))
        throw OptionError("min_angle_goal must be in [0, 70.5) degrees, got " + std::to_string(o.min_angle_goal));
    if (!(o.max_angle_goal > 70.5 && o.max_angle_goal <= 180))
        throw OptionError("max_angle_goal must be in (70.5, 180] degrees, got " + std::to_string(o.max_angle_goal));
    if (!(o.time_limit >= 0) || !std::isfinite(o.time_limit))
        throw OptionError("time_limit must be a finite number of seconds >= 0, got " + std::to_string(o.time_limit));
    const ImproveTuning& a = o.advanced;
    if (a.max_rounds < 0) throw OptionError("advanced.max_rounds must be >= 0, got " + std::to_string(a.max_rounds));
    if (a.max_failed_rounds < 1)
        throw OptionError("advanced.max_failed_rounds must be >= 1, got " + std::to_string(a.max_failed_rounds));
    if (a.resize_escape_max_tets < 0)
        throw OptionError("advanced.resize_escape_max_tets must be >= 0, got " + std::to_string(a.resize_escape_max_tets));
    if (!(a.min_relative_gain >= 0 && a.min_relative_gain < 1))
        throw OptionError("advanced.min_relative_gain must be in [0, 1), got " + std::to_string(a.min_relative_gain));
    if (!(a.worst_fraction > 0 && a.worst_fraction <= 1))
        throw OptionError("advanced.worst_fraction must be in (0, 1], got " + std::to_string(a.worst_fraction));
    if (a.size_max_rounds < 0) throw OptionError("advanced.size_max_rounds must be >= 0, got " + std::to_string(a.size_max_rounds));
    if (!(a.size_relaxation == 0 || (std::isfinite(a.size_relaxation) && a.size_relaxation >= 1)))
        throw OptionError("advanced.size_relaxation must be 0 (default) or a finite number >= 1, got " +
                          std::to_string(a.size_relaxation));
    if (a.tensor_stages < 0 || a.tensor_stages > 100)
        throw OptionError("advanced.tensor_stages must be in 0..100 (0 = auto), got " + std::to_string(a.tensor_stages));
    if (!(a.tensor_stage_ratio > 1) || !std::isfinite(a.tensor_stage_ratio))
        throw OptionError("advanced.tensor_stage_ratio must be a finite number > 1, got " + std::to_string(a.tensor_stage_ratio));
}

namespace {

/// E(x)^t, by the eigendecomposition of eq. 7.1: U diag(S_i^t) Uᵀ.
Mat3 spd_power(const Mat3& m, double t) {
    const Eigen::SelfAdjointEigenSolver<Mat3> es(m);
    const Vec3 lambda = es.eigenvalues().cwiseMax(1e-300).array().pow(t).matrix();
    return es.eigenvectors() * lambda.asDiagonal() * es.eigenvectors().transpose();
}

TensorField tensor_power(const TensorField& e, double t) {
    std::ostringstream d;
    d << "(" << e.description() << ")^" << t;
    if (e.is_constant()) {
        TensorField f = TensorField::constant(spd_power(e(Vec3::Zero()), t));
        f.set_description(d.str());
        return f;
    }
    return TensorField::from_function([e, t](const Vec3& x) { return spd_power(e(x), t); }, d.str());
}

/// Largest eigenvalue ratio λmax/λmin of E at the mesh's vertices.
double max_anisotropy(const TetMesh& mesh, const TensorField& e) {
    auto ratio = [](const Mat3& m) {
        const Eigen::SelfAdjointEigenSolver<Mat3> es(m, Eigen::EigenvaluesOnly);
        return es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
    };
    if (e.is_constant()) return ratio(e(Vec3::Zero()));
    double k = 1.0;
    for (VertexId v = 0; v < mesh.vertex_capacity(); ++v)
        if (mesh.vertex_alive(v)) k = std::max(k, ratio(e(mesh.point(v))));
    return k;
}

}  // namespace

ImproveResult improve_mesh(TetMesh& mesh, const ImproveOptions& options, const Logger& logger,
                           const ProgressCallback& progress) {
    return improve_mesh_filtered(mesh, options, ImproveHooks{}, logger, progress);
}

ImproveResult improve_mesh_filtered(TetMesh& mesh, const ImproveOptions& options, const ImproveHooks& hooks,
                                    const Logger& logger, const ProgressCallback& progress) {
    validate_improve_options(options);
    if (options.seed != 0) mesh = seeded_renumbering(mesh, options.seed, options.parallel.threads);
    // Anisotropy with size control (ch. 7), optionally in stages: approach E
    // through E^(k/n), k = 1..n, each with size control and the schedule
    // (the last one in full), so that each stage is only mildly anisotropic
    // relative to the previous mesh. Not needed for diag(3,1,1) on cube1k
    // (one stage is as good, in half the time), hence off by default.
    const bool sized = options.quality.tensor && !options.sizes.keep_input &&
                       (options.sizes.field || options.advanced.tensor_size_control) && options.advanced.size_control_phase;
    int stages = 1;
    if (sized) {
        if (options.advanced.tensor_stages > 0) {
            stages = options.advanced.tensor_stages;
        } else {
            const double k = max_anisotropy(mesh, options.quality.tensor);
            stages = std::clamp(static_cast<int>(std::ceil(std::log(k) / std::log(options.advanced.tensor_stage_ratio) - 1e-9)),
                                1, 8);
        }
    }
    if (stages <= 1) {
        Schedule s(mesh, options, logger, progress, hooks);
        ImproveResult r = s.run();
        r.tensor_stages = options.quality.tensor ? 1 : 0;
        return r;
    }
    const auto t0 = Clock::now();
    auto since = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
    ImproveOptions base = options;
    if (!base.sizes.field) {  // the ideal length is fixed once, from the input
        const double median = median_edge_length(mesh);
        if (!(median > 0)) throw OptionError("tensor size control: the mesh has no edge of positive length");
        base.sizes.field = SizeField::constant(median);
        base.sizes.field.set_description("median physical input edge length " + std::to_string(median) +
                                        " (isotropic space, tensor " + options.quality.tensor.description() + ")");
    }
    const double s = base.sizes.shortest != 0 ? base.sizes.shortest : 0.5;
    const double l = base.sizes.longest != 0 ? base.sizes.longest : 1.5;
    const QualitySummary before = summarize_quality(mesh, options.quality, options.parallel.threads);
    const EdgeLengthSummary edges_before = summarize_edge_lengths(mesh, base.sizes.field, s, l, options.quality.tensor);
    std::vector<PassRecord> passes;
    std::vector<OperationCount> ops;
    auto merge = [&](const ImproveResult& r, const std::string& prefix, double offset) {
        for (PassRecord p : r.passes) {
            p.name = prefix + p.name;
            p.elapsed += offset;
            passes.push_back(p);
        }
        for (const OperationCount& c : r.operations) {
            auto it = std::find_if(ops.begin(), ops.end(), [&](const OperationCount& x) { return x.name == c.name; });
            if (it == ops.end()) {
                ops.push_back(c);
            } else {
                it->attempts += c.attempts;
                it->successes += c.successes;
                it->seconds += c.seconds;
            }
        }
    };
    long regressions = 0;
    for (int k = 1; k < stages; ++k) {
        ImproveOptions o = base;
        o.quality.tensor = tensor_power(options.quality.tensor, static_cast<double>(k) / stages);
        o.min_angle_goal = 0.0;  // the goals are for the final mesh
        o.max_angle_goal = 180.0;
        o.advanced.max_failed_rounds = 1;  // an intermediate stage need not converge
        if (options.time_limit > 0) {
            o.time_limit = options.time_limit - since();
            if (o.time_limit <= 0) break;
        }
        logger.info("anisotropy stage " + std::to_string(k) + "/" + std::to_string(stages) + ": tensor " +
                    o.quality.tensor.description());
        const double offset = since();
        Schedule sk(mesh, o, logger, progress, hooks);
        const ImproveResult rk = sk.run();
        regressions += rk.quality_regressions;
        merge(rk, "stage " + std::to_string(k) + "/" + std::to_string(stages) + " ", offset);
        if (rk.stop_reason == "cancelled by the caller") break;
    }
    ImproveOptions o = base;
    if (options.time_limit > 0) o.time_limit = std::max(1e-9, options.time_limit - since());
    const double offset = since();
    Schedule last(mesh, o, logger, progress, hooks);
    ImproveResult r = last.run();
    std::vector<PassRecord> own = std::move(r.passes);
    std::vector<OperationCount> own_ops = std::move(r.operations);
    r.passes.clear();
    r.operations.clear();
    ImproveResult tmp;
    tmp.passes = std::move(own);
    tmp.operations = std::move(own_ops);
    merge(tmp, "", offset);
    r.passes = std::move(passes);
    r.operations = std::move(ops);
    r.before = before;
    r.size.before = edges_before;
    r.quality_regressions += regressions;
    r.seconds = since();
    r.tensor_stages = stages;
    if (r.status == ImproveStatus::unchanged) r.status = ImproveStatus::improved;
    return r;
}

std::string improve_result_to_json(const ImproveResult& r) {
    std::ostringstream o;
    o << std::setprecision(17);
    auto summary = [&](const QualitySummary& s) {
        o << "{\"tets\": " << s.tets << ", \"vertices\": " << s.vertices << ", \"min_dihedral\": " << s.min_dihedral_deg
          << ", \"max_dihedral\": " << s.max_dihedral_deg << ", \"worst_biasedminsine\": " << s.worst_biased_min_sine
          << ", \"worst_minsine\": " << s.worst_min_sine << ", \"worst_vlrms3\": " << s.worst_volume_length << "}";
    };
    o << "{\"status\": \""
      << (r.status == ImproveStatus::goal_met ? "goal_met" : r.status == ImproveStatus::improved ? "improved" : "unchanged")
      << "\", \"stop_reason\": \"" << r.stop_reason << "\", \"resize_escape\": \"" << r.resize_escape
      << "\", \"seconds\": " << r.seconds
      << ", \"quality_regressions\": " << r.quality_regressions;
    if (!r.tensor.empty()) {
        o << ", \"tensor\": \"";
        for (char c : r.tensor) o << ((c == '"' || c == '\\') ? "\\" : "") << c;
        o << "\", \"tensor_stages\": " << r.tensor_stages;
    }
    o << ", \"before\": ";
    summary(r.before);
    o << ", \"after\": ";
    summary(r.after);
    if (r.size.active) {
        auto edges = [&](const EdgeLengthSummary& e) {
            o << "{\"edges\": " << e.edges << ", \"min_length\": " << e.min_length
              << ", \"median_length\": " << e.median_length << ", \"max_length\": " << e.max_length
              << ", \"min_ratio\": " << e.min_ratio << ", \"median_ratio\": " << e.median_ratio
              << ", \"max_ratio\": " << e.max_ratio << ", \"too_short\": " << e.too_short
              << ", \"too_long\": " << e.too_long << ", \"fraction_in_range\": " << e.fraction_in_range << "}";
        };
        std::string field;
        for (char c : r.size.field) {
            if (c == '"' || c == '\\') field += '\\';
            field += c;
        }
        o << ", \"size\": {\"field\": \"" << field << "\", \"shortest\": " << r.size.shortest
          << ", \"longest\": " << r.size.longest << ", \"phase_ran\": " << (r.size.phase_ran ? "true" : "false")
          << ", \"phase_rounds\": " << r.size.phase_rounds << ", \"phase_contractions\": " << r.size.phase_contractions
          << ", \"phase_insertions\": " << r.size.phase_insertions << ", \"phase_equalized\": " << r.size.phase_equalized
          << ", \"phase_seconds\": " << r.size.phase_seconds
          << ", \"phase_stop_reason\": \"" << r.size.phase_stop_reason << "\", \"rejections\": " << r.size.rejections
          << ", \"before\": ";
        edges(r.size.before);
        o << ", \"after_phase\": ";
        edges(r.size.after_phase);
        o << ", \"after\": ";
        edges(r.size.after);
        o << "}";
    }
    if (r.surface.active) {
        const SurfaceReport& s = r.surface;
        o << ", \"surface\": {\"bound\": " << s.bound << ", \"diagonal\": " << s.diagonal
          << ", \"output_to_input\": " << s.output_to_input << ", \"input_to_output\": " << s.input_to_output
          << ", \"hausdorff\": " << s.hausdorff() << ", \"volume_before\": " << s.volume_before
          << ", \"volume_after\": " << s.volume_after << ", \"volume_change\": " << s.volume_change()
          << ", \"feature_edges\": " << s.feature_edges << ", \"segment_vertices\": " << s.segment_vertices
          << ", \"corner_vertices\": " << s.corner_vertices << "}";
    }
    o << ", \"operations\": [";
    for (size_t i = 0; i < r.operations.size(); ++i) {
        const auto& c = r.operations[i];
        o << (i ? ", " : "") << "{\"name\": \"" << c.name << "\", \"attempts\": " << c.attempts
          << ", \"successes\": " << c.successes << ", \"seconds\": " << c.seconds << "}";
    }
    o << "], \"passes\": [";
    for (size_t i = 0; i < r.passes.size(); ++i) {
        const auto& p = r.passes[i];
        o << (i ? ", " : "") << "{\"name\": \"" << p.name << "\", \"elapsed\": " << p.elapsed
          << ", \"min_dihedral\": " << p.min_dihedral << ", \"max_dihedral\": " << p.max_dihedral
          << ", \"worst_quality\": " << p.worst_quality << ", \"tets\": " << p.tets
          << ", \"success\": " << (p.success ? "true" : "false") << ", \"attempts\": " << p.attempts
          << ", \"thresholded_means\": [";
        for (size_t k = 0; k < p.thresholded_means.size(); ++k) o << (k ? ", " : "") << p.thresholded_means[k];
        o << "]}";
    }
    o << "]}";
    return o.str();
}

}  // namespace remesh

// The size-control phase, §6.3 (Listings 6.1-6.3); see size_control.hpp.
#include "passes/size_control.hpp"

#include "ops/edge_removal.hpp"
#include "passes/smoothing_pass.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

namespace remesh {

namespace {

struct RatedEdge {
    double rho;
    VertexId a, b;
};

// Every distinct edge with its normalized length; the extremes and counts.
struct Census {
    std::vector<RatedEdge> short_edges, long_edges;
    double min_rho = std::numeric_limits<double>::infinity();
    double max_rho = 0.0;
    long edges = 0;
    long out_of_range() const { return static_cast<long>(short_edges.size() + long_edges.size()); }
};

Census census(const TetMesh& mesh, const SizeLimits& limits) {
    std::vector<std::pair<VertexId, VertexId>> edges;
    unique_edges(mesh, edges);
    Census c;
    c.edges = static_cast<long>(edges.size());
    for (const auto& [a, b] : edges) {
        const double r = limits.ratio(mesh.point(a), mesh.point(b));
        if (std::isnan(r)) continue;
        c.min_rho = std::min(c.min_rho, r);
        c.max_rho = std::max(c.max_rho, r);
        if (r < limits.shortest) c.short_edges.push_back({r, a, b});
        else if (r > limits.longest) c.long_edges.push_back({r, a, b});
    }
    auto by_rho = [](const RatedEdge& x, const RatedEdge& y) {
        return std::tie(x.rho, x.a, x.b) < std::tie(y.rho, y.a, y.b);
    };
    std::sort(c.short_edges.begin(), c.short_edges.end(), by_rho);                                 // shortest first
    std::sort(c.long_edges.begin(), c.long_edges.end(), [&](auto& x, auto& y) { return by_rho(y, x); });  // longest first
    return c;
}

double current_ratio(const TetMesh& mesh, const SizeLimits& limits, VertexId a, VertexId b) {
    if (!mesh.vertex_alive(a) || !mesh.vertex_alive(b) || mesh.find_edge_tet(a, b) == kNone)
        return std::numeric_limits<double>::quiet_NaN();
    return limits.ratio(mesh.point(a), mesh.point(b));
}

std::vector<TetId> all_tets(const TetMesh& mesh) {
    std::vector<TetId> k;
    k.reserve(mesh.num_tets());
    for (TetId t = 0; t < mesh.tet_capacity(); ++t)
        if (mesh.tet_alive(t)) k.push_back(t);
    return k;
}

}  // namespace

bool edge_contract_size(TetMesh& mesh, VertexId a, VertexId b, const ContractionOptions& opt, const OpContext& ctx) {
    const TetId t = mesh.find_edge_tet(a, b);
    if (t == kNone) return false;
    if (contract_edge(mesh, a, b, opt, ctx).changed) return true;
    // The edges of the tets around (a, b) that remove a or b when contracted
    // into their other endpoint, shortest first (Listing 6.1, lines 5-7).
    EdgeRing ring;
    detail::ring_from_tet(mesh, t, a, b, ring);
    std::vector<std::tuple<double, VertexId, VertexId>> tries;  // (length, keep, remove)
    for (VertexId x : ring.ring)
        for (VertexId r : {a, b})
            tries.emplace_back(ctx.size_limits ? tensor_length(ctx.size_limits->tensor, mesh.point(x), mesh.point(r))
                                               : (mesh.point(x) - mesh.point(r)).norm(),
                               x, r);
    std::sort(tries.begin(), tries.end());
    for (const auto& [len, keep, remove] : tries) {
        if (!mesh.vertex_alive(remove) || !mesh.vertex_alive(keep)) continue;
        if (contract_edge_onto(mesh, keep, remove, opt, ctx).changed) return true;
    }
    return false;
}

namespace {

template <class Report, class Stop>
void equalize(TetMesh& mesh, const SizeLimits& limits, const SizeControlSettings& st, const OpContext& base,
              SizeControlResult& res, Report& report, Stop& stop) {
    if (!(st.equalize_below > limits.shortest) || !st.passes.operations.contraction) return;
    OpContext ctx = base;
    ctx.require_improvement = false;
    ctx.size_limits = &limits;
    ContractionOptions co = st.passes.contract;
    co.insensitive_floor = st.equalize_quality_floor;
    const SizeLimits below(limits.field, st.equalize_below, std::numeric_limits<double>::infinity(), limits.tensor);
    for (int sweep = 0; sweep < 3 && !stop(); ++sweep) {
        const Census c = census(mesh, below);
        long ok = 0;
        for (const RatedEdge& e : c.short_edges) {
            const double r = current_ratio(mesh, limits, e.a, e.b);
            if (!(r < st.equalize_below)) continue;
            if (contract_edge(mesh, e.a, e.b, co, ctx).changed) ++ok;
        }
        res.equalized += ok;
        report("size equalization", ok);
        if (ok == 0) break;
    }
}

}  // namespace

SizeControlResult run_size_control(TetMesh& mesh, const SizeLimits& limits, const SizeControlSettings& st,
                                   const OpContext& base) {
    SizeControlResult res;
    Census c = census(mesh, limits);
    if (c.out_of_range() == 0) {
        res.stop_reason = "every edge in range";
        return res;
    }
    res.ran = true;
    auto stop = [&] { return st.stop && st.stop(); };
    auto report = [&](const char* name, long successes) {
        if (st.after_pass) st.after_pass(name, successes);
    };

    OpContext free_ctx = base;  // hill climbing, no size limits (Listing 6.3, lines 1-2)
    free_ctx.require_improvement = true;
    free_ctx.size_limits = nullptr;
    OpContext limited_ctx = base;  // hill climbing under [s, l] (lines 14-15)
    limited_ctx.require_improvement = true;
    limited_ctx.size_limits = &limits;
    const SizeLimits upper(limits.field, 0.0, limits.longest, limits.tensor);
    const SizeLimits lower(limits.field, limits.shortest, std::numeric_limits<double>::infinity(), limits.tensor);
    OpContext contract_ctx = base;  // Listing 6.1
    contract_ctx.require_improvement = false;
    contract_ctx.size_limits = &upper;
    OpContext insert_ctx = base;  // Listing 6.2
    insert_ctx.require_improvement = false;
    insert_ctx.size_limits = &lower;
    InsertionOptions insertion = st.passes.insert;
    insertion.cavity.keep_vertices = true;

    auto global_passes = [&](const OpContext& ctx) {
        if (st.passes.operations.smoothing && !stop()) {
            SmoothingPass pass(st.passes.smooth);
            report("size smoothing", pass.run_all(mesh, ctx).moved);
        }
        if (st.passes.topological() && !stop()) {
            const long before = mesh.num_tets();
            topological_pass(mesh, all_tets(mesh), ctx, st.passes.topo);
            report("size topological", std::abs(mesh.num_tets() - before));
        }
    };

    global_passes(free_ctx);
    c = census(mesh, limits);
    // Progress: fewer out-of-range edges, or a smaller fraction of them
    // (refinement first multiplies the long edges it then removes).
    auto fraction = [&](const Census& x) { return static_cast<double>(x.out_of_range()) / std::max(1L, x.edges); };
    long best_out = c.out_of_range();
    double best_fraction = fraction(c);
    int stalled = 0;
    while (c.out_of_range() > 0) {
        if (stop()) {
            res.stop_reason = "stopped (time limit or cancel)";
            return res;
        }
        if (res.rounds >= st.max_rounds) {
            res.stop_reason = "round limit reached";
            equalize(mesh, limits, st, base, res, report, stop);
            return res;
        }
        ++res.rounds;
        if (st.passes.operations.contraction && !c.short_edges.empty()) {
            long ok = 0;
            for (const RatedEdge& e : c.short_edges) {
                const double r = current_ratio(mesh, limits, e.a, e.b);
                if (!(r < limits.shortest)) continue;  // gone, or no longer short
                if (edge_contract_size(mesh, e.a, e.b, st.passes.contract, contract_ctx)) ++ok;
                else ++res.contraction_failures;
            }
            res.contractions += ok;
            report("size contraction", ok);
        }
        if (st.passes.operations.insertion && !stop()) {
            const Census now = census(mesh, limits);
            long ok = 0;
            for (const RatedEdge& e : now.long_edges) {
                const double r = current_ratio(mesh, limits, e.a, e.b);
                if (!(r > limits.longest)) continue;
                if (split_edge(mesh, e.a, e.b, insertion, insert_ctx).changed) ++ok;
                else ++res.insertion_failures;
            }
            res.insertions += ok;
            if (!now.long_edges.empty()) report("size insertion", ok);
        }
        Census next = census(mesh, limits);
        if (next.max_rho >= c.max_rho && next.min_rho <= c.min_rho) {  // Listing 6.3, line 14
            global_passes(limited_ctx);
            next = census(mesh, limits);
        }
        const bool progress = next.out_of_range() < best_out || fraction(next) < best_fraction - 1e-3;
        best_out = std::min(best_out, next.out_of_range());
        best_fraction = std::min(best_fraction, fraction(next));
        if (progress) {
            stalled = 0;
        } else if (++stalled >= st.max_stalled_rounds) {
            c = std::move(next);
            res.stop_reason = std::to_string(c.out_of_range()) + " edges out of range after " +
                              std::to_string(stalled) + " rounds without progress";
            equalize(mesh, limits, st, base, res, report, stop);
            return res;
        }
        c = std::move(next);
    }
    res.stop_reason = "every edge in range";
    equalize(mesh, limits, st, base, res, report, stop);
    return res;
}

}  // namespace remesh

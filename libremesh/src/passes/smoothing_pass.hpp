#pragma once
// SmoothingPass (reference §4.2.1, Listing 4.1): nonsmooth optimization-based
// smoothing of every vertex of a set K of tets, returning K' = K ∪ every tet
// that had a vertex moved (internal header).
#include "ops/operation.hpp"
#include "ops/smoothing.hpp"

#include <remesh/tet_mesh.hpp>

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace remesh {

class SpeculativeRounds;  // ops/speculative_rounds.hpp

/// What one smoothing pass did.
struct SmoothingPassResult {
    /// K': the alive tets of K in their given order (duplicates dropped),
    /// followed by the tets outside K that had a vertex moved, ascending.
    std::vector<TetId> tets;
    long vertices = 0;         ///< distinct vertices of K
    long attempted = 0;        ///< of those, movable under the boundary mode
    long moved = 0;            ///< vertices that moved
    double objective_gain = 0.0;  ///< Σ over moved vertices of (objective after − before)
    double seconds = 0.0;      ///< wall time of the pass
    bool changed() const { return moved > 0; }
};

/// Reusable pass object: keeps the smoothing workspace and scratch buffers
/// so that repeated passes (e.g. cavity improvement after each insertion,
/// §3.4.2) do not allocate in steady state. Not thread-safe; use one per thread.
class SmoothingPass {
public:
    explicit SmoothingPass(SmoothingOptions options = {}) : m_options(options) {}

    /// Remember vertices whose smoothing did not move them, with a hash of
    /// their star (ids and coordinates), and skip them in later runs while the
    /// star is unchanged: the attempt would repeat exactly. Used by the static
    /// schedule, whose passes revisit mostly converged regions.
    void remember_converged(bool on) { m_remember = on; }

    const SmoothingOptions& options() const { return m_options; }
    SmoothingOptions& options() { return m_options; }

    /// Listing 4.1: V = vertices of the tets of K (dead tets are skipped);
    /// smooth each vertex of V once, in ascending handle order (deterministic);
    /// return K'. Counters and time go to ctx.stats[OpKind::smoothing] per
    /// vertex (see smooth_vertex) and to the result.
    /// With `spec` and at least 1024 vertices
    /// the vertices are smoothed in speculative rounds on ctx.threads
    /// threads (speculative_rounds.hpp), in a hashed order that spreads a
    /// round over the mesh; the result is then the same for every thread
    /// count, but differs from the sequential order's.
    SmoothingPassResult run(TetMesh& mesh, const std::vector<TetId>& K, const OpContext& ctx,
                            SpeculativeRounds* spec = nullptr);

    /// The same over every alive tet of the mesh (K = all tets).
    SmoothingPassResult run_all(TetMesh& mesh, const OpContext& ctx, SpeculativeRounds* spec = nullptr);

    /// Workspace of the last smoothed vertex (diagnostics).
    const SmoothingWorkspace& workspace() const { return m_ws; }

private:
    void run_speculative(TetMesh& mesh, const OpContext& ctx, SpeculativeRounds& spec, SmoothingPassResult& res);

    // What the test of one vertex found (speculative rounds).
    struct Speculation {
        bool skipped = false;  // converged memo hit
        std::uint64_t sig = 0;
        Vec3 x = Vec3::Zero();  // new position
        double gain = 0.0;
        std::vector<TetId> star;
    };

    SmoothingOptions m_options;
    std::vector<SmoothingWorkspace> m_thread_ws;
    std::vector<Speculation> m_spec;
    std::vector<VertexId> m_order;
    SmoothingWorkspace m_ws;
    std::vector<VertexId> m_vertices;
    std::vector<TetId> m_touched;
    std::vector<TetId> m_sorted_k;
    std::vector<TetId> m_all;
    bool m_remember = false;
    std::unordered_map<VertexId, std::uint64_t> m_converged;
};

/// One-shot convenience wrapper around SmoothingPass::run.
SmoothingPassResult smoothing_pass(TetMesh& mesh, const std::vector<TetId>& K, const SmoothingOptions& options,
                                   const OpContext& ctx);

}  // namespace remesh

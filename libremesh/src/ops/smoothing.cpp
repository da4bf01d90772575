// Nonsmooth optimization-based vertex smoothing (reference §3.2; see
// smoothing.hpp for the algorithm and its parameters).
#include "ops/smoothing.hpp"

#include "ops/min_norm_point.hpp"
#include "ops/surface_bound.hpp"
#include "size/size_limits.hpp"

#include <remesh/predicates.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace remesh {
namespace {

enum class Constraint { none, plane, line };

/// A search direction and the step and gain its linear model predicts.
struct Candidate {
    Vec3 d = Vec3::Zero();
    double alpha = 0.0;
    double gain = 0.0;
};

/// Per-call description of the smoothed vertex.
struct Setup {
    Constraint constraint = Constraint::none;
    Vec3 dir = Vec3::Zero();  // plane normal or line direction (unit)
    Vec3 x0 = Vec3::Zero();   // the plane/line passes through the starting position
    bool quadric = false;     // add the vertex quality α − βQ̂ (§3.2.5)
    // Quadric about the home position h, Q(h + e) = Q(h) + 2 g·e + e·A e
    // with g = A h + b: evaluated this way its variation near home carries no
    // cancellation error (the expanded form x·Ax + 2b·x + c loses ~1e-16 |x|²,
    // which β/L² would turn into spurious moves).
    const Mat3* q_a = nullptr;
    Vec3 q_home = Vec3::Zero();
    Vec3 q_g = Vec3::Zero();
    double q_at_home = 0.0;
    double q_scale = 0.0;     // β / L²
    double q_offset = 0.0;    // α
    double length = 0.0;      // local length scale L
    // Hausdorff mode, a segment vertex: the other ends of its two feature
    // edges (kNone if they are not known), for the feature lines' test.
    VertexId feature_a = kNone, feature_b = kNone;
};

/// Projection of a vector onto the constraint subspace (§3.2.4, Figure 3.8b).
inline Vec3 project_vector(const Setup& s, const Vec3& g) {
    switch (s.constraint) {
        case Constraint::plane: return g - s.dir * s.dir.dot(g);
        case Constraint::line: return s.dir * s.dir.dot(g);
        default: return g;
    }
}

/// Projection of a point onto the constraint plane/line through x0, so that
/// rounding never lets a constrained vertex drift off it.
inline Vec3 project_point(const Setup& s, const Vec3& x) {
    if (s.constraint == Constraint::none) return x;
    return s.x0 + project_vector(s, x - s.x0);
}

inline double quadric_value(const Setup& s, const Vec3& x) {
    const Vec3 e = x - s.q_home;
    return s.q_at_home + 2.0 * s.q_g.dot(e) + e.dot(*s.q_a * e);
}
inline Vec3 quadric_gradient(const Setup& s, const Vec3& x) { return 2.0 * (s.q_g + *s.q_a * (x - s.q_home)); }
inline double quadric_quality(const Setup& s, const Vec3& x) { return s.q_offset - s.q_scale * quadric_value(s, x); }

/// The rest of evaluate_functions once the tet functions at x are in
/// ws.values/ws.gradients: the worst tet quality, the quadric term of
/// §3.2.5, and the minimum.
double finish_functions(const Setup& s, const Vec3& x, SmoothingWorkspace& ws, double& worst_tet) {
    const int nt = static_cast<int>(ws.opposite.size());
    const int k = ws.functions_per_tet;
    double* values = ws.values.data();
    Vec3* grads = ws.gradients.data();
    int n = 0;
    worst_tet = INFINITY;
    for (int t = 0; t < nt; ++t) {
        double tq = values[n];
        for (int i = 1; i < k; ++i) tq = std::min(tq, values[n + i]);
        worst_tet = std::min(worst_tet, tq);
        n += k;
    }
    double f = worst_tet;
    if (s.quadric) {
        values[n] = quadric_quality(s, x);
        grads[n] = -s.q_scale * quadric_gradient(s, x);
        f = std::min(f, values[n]);
        ++n;
    }
    ws.values.resize(n);  // never grows beyond the reserved size
    ws.gradients.resize(n);
    return f;
}

/// Every quality function and its gradient at x (§3.2.1). Returns the
/// minimum; `worst_tet` receives the worst tet quality.
double evaluate_functions(const QualityOptions& qo, const Setup& s, const Vec3& x, SmoothingWorkspace& ws,
                          double& worst_tet) {
    if (star_kernel_applies(qo)) {
        star_sine_functions(qo, ws.faces, x, ws.values.data(), ws.gradients.data());
        ws.functions_per_tet = 6;
        return finish_functions(s, x, ws, worst_tet);
    }
    int n = 0;
    for (const OppositeFace& o : ws.opposite) {
        ws.functions_per_tet = quality_functions(qo, o, x, ws.values.data() + n, ws.gradients.data() + n);
        n += ws.functions_per_tet;
    }
    return finish_functions(s, x, ws, worst_tet);
}

/// The objective min_i f_i(x), returning early (with some value <= floor) as
/// soon as a function is <= floor. `hint` is the tet tried first (the last
/// one found bad) and is updated.
double evaluate_objective(const QualityOptions& qo, const Setup& s, const Vec3& x, const SmoothingWorkspace& ws,
                          double floor, int& hint) {
    const int nt = static_cast<int>(ws.opposite.size());
    double f = INFINITY;
    if (s.quadric) {
        f = quadric_quality(s, x);
        if (f <= floor) return f;
    }
    if (hint >= 0 && hint < nt) {
        f = std::min(f, tet_quality(qo, ws.opposite[hint], x));
        if (f <= floor) return f;
    }
    for (int t = 0; t < nt; ++t) {
        if (t == hint) continue;
        const double q = tet_quality(qo, ws.opposite[t], x);
        if (q <= floor) {
            hint = t;
            return q;
        }
        f = std::min(f, q);
    }
    return f;
}

/// evaluate_objective for a line-search trial point: the same value, and if
/// it is above floor (the point will be accepted) every tet's functions and
/// gradients at x in ws.trial_values/ws.trial_gradients, so that accepting
/// the point (adopt_trial) needs no second evaluation of the star.
double evaluate_trial(const QualityOptions& qo, const Setup& s, const Vec3& x, SmoothingWorkspace& ws,
                      double floor, int& hint) {
    const int nt = static_cast<int>(ws.opposite.size());
    const int k = ws.functions_per_tet;
    double* values = ws.trial_values.data();
    Vec3* grads = ws.trial_gradients.data();
    auto quality = [&](int t) {
        double q;
        quality_functions_if_above(qo, ws.opposite[t], x, floor, q, values + t * k, grads + t * k);
        return q;
    };
    double f = INFINITY;
    if (s.quadric) {
        f = quadric_quality(s, x);
        if (f <= floor) return f;
    }
    if (star_kernel_applies(qo)) {
        // The tet found bad last time first, its value alone (tet_quality:
        // the same number); then the whole star, a register of tets at a
        // time (the hint, above the floor, cannot be the first one below).
        if (hint >= 0 && hint < nt) {
            f = std::min(f, tet_quality(qo, ws.opposite[hint], x));
            if (f <= floor) return f;
        }
        double q;
        const int bad = star_sine_trial(qo, ws.faces, x, floor, q, values, grads);
        if (bad >= 0) {
            hint = bad;
            return q;
        }
        return std::min(f, q);
    }
    if (hint >= 0 && hint < nt) {
        f = std::min(f, quality(hint));
        if (f <= floor) return f;
    }
    for (int t = 0; t < nt; ++t) {
        if (t == hint) continue;
        const double q = quality(t);
        if (q <= floor) {
            hint = t;
            return q;
        }
        f = std::min(f, q);
    }
    return f;
}

/// Makes the functions evaluate_trial stored at x (which must have returned
/// a value above its floor) the current ones: as evaluate_functions(x).
double adopt_trial(const Setup& s, const Vec3& x, SmoothingWorkspace& ws, double& worst_tet) {
    const std::size_t n = ws.values.size();
    ws.trial_values.resize(n);  // within the reserved capacity: keeps the contents
    ws.trial_gradients.resize(n);
    std::swap(ws.values, ws.trial_values);
    std::swap(ws.gradients, ws.trial_gradients);
    return finish_functions(s, x, ws, worst_tet);
}

/// A move is accepted only if it raises the objective by more than this (in
/// quality units), so that no move is made for a gain at the level of
/// rounding (qualities evaluated with the vertices in another order differ by
/// ~1e-16).
constexpr double kMinAcceptedGain = 1e-12;

/// Number of active-set tolerances tried per iteration: tol, tol/10, ...,
/// and finally the exact minimum only.
constexpr int kToleranceLevels = 10;

/// The indices of the smallest value, in ascending order (the first is the
/// one a scan for the strictly smallest value finds; NaN values never match).
/// The same for every search direction of an iteration: computed once.
void lowest_values(const double* v, int n, std::vector<int>& lowest) {
    int c = 0;
    for (int i = 1; i < n; ++i)
        if (v[i] < v[c]) c = i;
    lowest.assign(1, c);
    for (int i = c + 1; i < n; ++i)
        if (v[i] == v[c]) lowest.push_back(i);
}

/// The linearized functions along d: lines v_i + α s_i with slopes
/// s_i = g_i·d (written to `s` as they are needed). `live` is scratch for n
/// indices: the lines that can still meet the envelope ahead (slope below
/// the current line's); as the current slope only decreases, a line dropped
/// from it is never needed again.
struct EnvelopeLines {
    const double* v;
    const Vec3* g;
    int n;
    const std::vector<int>& lowest;  // lowest_values(v)
    double* s;
    int* live;
};

/// One step of the walk on line c from α = a: the next breakpoint (at most
/// `next` on entry) and the line nc taking over there (-1 if none). Lines
/// that cannot meet the envelope ahead are dropped from `live`.
void envelope_round(const EnvelopeLines& L, int c, double a, int& num_live, double& next, int& nc) {
    const double vc = L.v[c], sc = L.s[c];
    int kept = 0;
    for (int j = 0; j < num_live; ++j) {
        const int i = L.live[j];
        const double ds = sc - L.s[i];
        if (!(ds > 0.0)) continue;
        L.live[kept++] = i;
        // Line i meets line c at t = (v_i − v_c)/ds; skip the division
        // unless t can be the next breakpoint (t <= next).
        const double dv = L.v[i] - vc;
        if (dv > next * ds) continue;
        const double t = std::max(a, dv / ds);
        if (t < next || (t == next && nc >= 0 && L.s[i] < L.s[nc])) {
            next = t;
            nc = i;
        }
    }
    num_live = kept;
}

/// The first round: every slope, then the lines below line c's slope in
/// ascending order (without branches: about half of them, unpredictably),
/// then envelope_round's breakpoint search over them — the same lines in the
/// same order, so the same result. The envelope walk was ~7 % of a schedule.
void first_envelope_round(const EnvelopeLines& L, const Vec3& d, int c, int& num_live, double& next, int& nc) {
    for (int i = 0; i < L.n; ++i) L.s[i] = L.g[i].dot(d);
    const double sc = L.s[c];
    int kept = 0;
    for (int i = 0; i < L.n; ++i) {
        L.live[kept] = i;
        kept += sc - L.s[i] > 0.0;
    }
    num_live = kept;
    envelope_round(L, c, 0.0, num_live, next, nc);
}

/// The linearized objective along d, m(α) = min_i (v_i + α s_i), is concave
/// and piecewise linear. Walk its lower envelope from α = 0 (on the lowest
/// line of least slope) to the first breakpoint where its slope becomes <= 0
/// (at most `cap`). Returns that α; `value` receives m(α).
double envelope_step(const EnvelopeLines& L, const Vec3& d, double cap, double& value) {
    int c = L.lowest[0];
    L.s[c] = L.g[c].dot(d);
    for (std::size_t j = 1; j < L.lowest.size(); ++j) {
        const int i = L.lowest[j];
        L.s[i] = L.g[i].dot(d);
        if (L.s[i] < L.s[c]) c = i;
    }
    double a = 0.0;
    int num_live = 0;
    for (int guard = 0; guard < L.n && L.s[c] > 0.0; ++guard) {
        double next = cap;
        int nc = -1;
        if (guard == 0)
            first_envelope_round(L, d, c, num_live, next, nc);  // also computes every slope
        else
            envelope_round(L, c, a, num_live, next, nc);
        a = next;
        if (nc < 0) break;  // reached the cap
        c = nc;
    }
    a = std::min(a, cap);
    value = L.v[c] + a * L.s[c];
    return a;
}

double worst_tet_quality(const QualityOptions& qo, const Vec3& x, const SmoothingWorkspace& ws) {
    double w = INFINITY;
    for (const OppositeFace& o : ws.opposite) w = std::min(w, tet_quality(qo, o, x));
    return w;
}

/// Exact validity of the star at x: every incident tet positively oriented.
bool star_valid(const Vec3& x, const SmoothingWorkspace& ws) {
    for (const OppositeFace& o : ws.opposite)
        if (orient3d(o.a, o.b, o.c, x) <= 0) return false;
    return true;
}

/// Mean squared length of the link edges (edges of the star not containing v).
double link_length2(const SmoothingWorkspace& ws) {
    double s = 0.0;
    for (const OppositeFace& o : ws.opposite)
        s += (o.a - o.b).squaredNorm() + (o.b - o.c).squaredNorm() + (o.c - o.a).squaredNorm();
    return ws.opposite.empty() ? 0.0 : s / (3.0 * static_cast<double>(ws.opposite.size()));
}

/// Fills ws.opposite for the star of v: for each tet the other three vertices
/// in an order (a,b,c) such that (a,b,c,v) is an even permutation of the tet,
/// hence positively oriented with v last. kFaceVertex[k] lists the face
/// opposite local vertex k with its outward normal, i.e. with v on the
/// negative side; reversing two of its entries puts v on the positive side.
void gather_star(const TetMesh& mesh, VertexId v, SmoothingWorkspace& ws) {
    ws.opposite.resize(ws.star.size());
    for (std::size_t i = 0; i < ws.star.size(); ++i) {
        const TetId t = ws.star[i];
        const TetVertices& tv = mesh.tet(t);
        const int k = mesh.local_index(t, v);
        const int* f = kFaceVertex[k];
        prepare_opposite_face(mesh.point(tv[f[0]]), mesh.point(tv[f[2]]), mesh.point(tv[f[1]]), ws.opposite[i]);
    }
}

// Hausdorff mode: a free boundary vertex moves in the plane that keeps the
// domain's volume. The star's volume is linear in the vertex's position x,
// Σ_t (b − a)×(c − a)·(x − a) / 6 over its tets (a, b, c, x), and the rest
// of the mesh does not change, so the enclosed volume is constant exactly
// on the plane through x0 normal to Σ_t n3. Without it the moves drift
// outward or inward as the tets like, each within the bound but adding up
// to a volume change of ε times the area. (An interior vertex's Σ n3 is 0; a
// boundary vertex whose umbrella's net area vanishes keeps the volume
// whatever it does, and stays free.)
void volume_preserving_plane(const SmoothingWorkspace& ws, double l2, Setup& s) {
    Vec3 g = Vec3::Zero();
    for (const OppositeFace& o : ws.opposite) g += o.n3;
    const double len = g.norm();
    if (!(len > 1e-9 * l2)) return;
    s.dir = g / len;
    s.constraint = Constraint::plane;
}

bool setup_vertex(const TetMesh& mesh, VertexId v, const SmoothingOptions& opt, SmoothingWorkspace& ws, Setup& s,
                  const QualityOptions* quality = nullptr, const SurfaceBound* bound = nullptr) {
    const VertexData& vd = mesh.vertex_data(v);
    s = Setup{};
    s.x0 = mesh.point(v);
    // Hausdorff mode (docs/hausdorff.md): a facet vertex of a curved patch
    // moves freely or in its volume-preserving plane (below), a segment
    // vertex along its feature's chord, and the
    // surface bound alone decides (ops/surface_bound.hpp). No quadric term:
    // as one more function under the max-min it can outbid the tets, so a
    // move could lower the worst tet of the mesh to raise the vertex's
    // quadric quality; the bound already keeps the surface near its input.
    const bool on_line = opt.boundary == BoundaryMode::hausdorff && vd.kind == VertexKind::segment;
    if (on_line && bound && bound->features && feature_neighbors(mesh, v, ws.star, bound, s.feature_a, s.feature_b) &&
        !(vd.dir.norm() > 0.5)) {
        // A bent feature line: along the chord of the two neighbours, which
        // is the line's tangent up to its curvature. The feature lines' test
        // bounds how far that takes it from the reference's line, as the
        // surface's bounds how far a facet vertex leaves the surface; put
        // back on the reference's line instead, the vertex lost more than it
        // gained (bunny_q at 1e-3 ended at 26.0° against 28.1°). Next to a
        // corner it moves along the corner's edge instead, so that the
        // feature edges at a corner keep their directions: turned, a short
        // one (a few ε long) narrows the angles between the feature lines
        // there, which cap the tets at the corner for the rest of the run
        // (octopus at 1e-3 ended at 7.4-7.9° over three seeds with the
        // chord, at 12.6-13.5° with this rule). Between two corners it stays.
        const bool corner_a = mesh.vertex_data(s.feature_a).kind == VertexKind::corner;
        const bool corner_b = mesh.vertex_data(s.feature_b).kind == VertexKind::corner;
        if (corner_a && corner_b) return false;
        Vec3 chord = mesh.point(s.feature_b) - mesh.point(s.feature_a);
        if (corner_a) chord = s.x0 - mesh.point(s.feature_a);
        if (corner_b) chord = mesh.point(s.feature_b) - s.x0;
        if (!(chord.norm() > 0)) return false;
        s.dir = chord.normalized();
        s.constraint = Constraint::line;
    } else if ((opt.boundary == BoundaryMode::constrained && vd.kind != VertexKind::interior) || on_line) {
        const double len = vd.dir.norm();
        if (!(len > 0.5)) return false;  // no usable plane/line
        s.dir = vd.dir / len;
        s.constraint = vd.kind == VertexKind::facet ? Constraint::plane : Constraint::line;
    }
    const double l2 = link_length2(ws);
    if (!(l2 > 0.0)) return false;
    s.length = std::sqrt(l2);
    if (opt.boundary == BoundaryMode::hausdorff && vd.kind == VertexKind::facet && bound && quality) {
        double worst = INFINITY;
        for (const OppositeFace& o : ws.opposite) worst = std::min(worst, tet_quality(*quality, o, s.x0));
        if (worst >= bound->free_below) volume_preserving_plane(ws, l2, s);
    }
    if (opt.boundary == BoundaryMode::quadric && vd.kind != VertexKind::interior) {
        const double m = vd.quadric.A.trace();  // number of original boundary faces (unit normals)
        if (m > 0.5) {
            s.quadric = true;
            s.q_a = &vd.quadric.A;
            s.q_home = vd.home;
            s.q_g = vd.quadric.A * vd.home + vd.quadric.b;
            s.q_at_home = std::max(0.0, vd.quadric(vd.home));  // 0 up to rounding (home lies on its planes)
            s.q_offset = opt.quadric_offset;
            s.q_scale = opt.quadric_scale / l2;
        }
    }
    return true;
}

}  // namespace

bool vertex_movable(const TetMesh& mesh, VertexId v, BoundaryMode mode) {
    if (v < 0 || v >= mesh.vertex_capacity() || !mesh.vertex_alive(v)) return false;
    const VertexData& d = mesh.vertex_data(v);
    if (d.fixed) return false;
    switch (d.kind) {
        case VertexKind::interior: return true;
        case VertexKind::facet:
        case VertexKind::segment: return mode != BoundaryMode::fixed;
        case VertexKind::corner: return mode == BoundaryMode::quadric;  // hausdorff: corners stay
    }
    return false;
}

double quadric_vertex_quality(const TetMesh& mesh, VertexId v, const Vec3& x, const SmoothingOptions& opt) {
    SmoothingWorkspace ws;
    mesh.vertex_star(v, ws.star);
    gather_star(mesh, v, ws);
    SmoothingOptions o = opt;
    o.boundary = BoundaryMode::quadric;
    Setup s;
    if (!setup_vertex(mesh, v, o, ws, s) || !s.quadric) return INFINITY;
    return quadric_quality(s, x);
}

namespace {

/// Sizes the workspace's per-function arrays for a star of `opposite` faces
/// (six dihedral functions per tet, plus the vertex's own quadric quality).
void size_function_arrays(SmoothingWorkspace& ws) {
    const std::size_t max_functions = 6 * ws.opposite.size() + 1;
    if (ws.values.capacity() < max_functions) {
        ws.values.reserve(max_functions);
        ws.gradients.reserve(max_functions);
        ws.active.reserve(max_functions);
        ws.slopes.reserve(max_functions);
        ws.near.reserve(max_functions);
        ws.trial_values.reserve(max_functions);
        ws.trial_gradients.reserve(max_functions);
        ws.live.reserve(max_functions);
    }
    ws.values.resize(max_functions);
    ws.gradients.resize(max_functions);
    ws.trial_values.resize(max_functions);
    ws.trial_gradients.resize(max_functions);
}

/// One smoothing of one vertex: the search from x0 (§3.2.1-3.2.2, or the
/// Laplacian comparison), then the checks of the result (validity, size
/// limits, spire guard, the caller's acceptance test) and the move.
class VertexSmoother {
public:
    VertexSmoother(TetMesh& mesh, VertexId v, const SmoothingOptions& opt, const OpContext& ctx,
                   SmoothingWorkspace& ws, const Setup& s)
        : m_mesh(mesh), m_v(v), m_opt(opt), m_ctx(ctx), m_qo(ctx.quality), m_ws(ws), m_s(s), m_x(s.x0) {
        m_f0 = evaluate_functions(m_qo, m_s, m_s.x0, m_ws, m_worst_tet);
        m_f = m_f0;
        m_ws.objective_before = m_ws.objective_after = m_f0;
        m_ws.worst_tet_before = m_ws.worst_tet_after = m_worst_tet;
    }

    /// Searches, checks and moves the vertex; true if it moved.
    bool run() {
        if (m_opt.laplacian) laplacian_step();
        else hill_climb();
        if (!(m_f - m_f0 > accepted_gain()) || m_x == m_s.x0) return false;
        if (!star_valid(m_x, m_ws)) return false;  // exact check: nothing inverts or degenerates
        if (m_ctx.size_limits && !within_size_limits()) return false;
        if (m_ctx.surface_bound && m_mesh.vertex_data(m_v).kind != VertexKind::interior) return move_within_bound();
        return move();
    }

private:
    double accepted_gain() const { return std::max(kMinAcceptedGain, m_opt.min_accepted_gain); }

    // Comparison only (§3.2, Figure 3.4): the neighbour average.
    void laplacian_step() {
        m_ws.neighbors.clear();
        for (TetId t : m_ws.star)
            for (VertexId w : m_mesh.tet(t))
                if (w != m_v) m_ws.neighbors.push_back(w);
        std::sort(m_ws.neighbors.begin(), m_ws.neighbors.end());
        m_ws.neighbors.erase(std::unique(m_ws.neighbors.begin(), m_ws.neighbors.end()), m_ws.neighbors.end());
        Vec3 avg = Vec3::Zero();
        for (VertexId w : m_ws.neighbors) avg += m_mesh.point(w);
        avg /= static_cast<double>(m_ws.neighbors.size());
        const Vec3 xn = project_point(m_s, avg);
        const double fn = evaluate_objective(m_qo, m_s, xn, m_ws, m_f0, m_hint);
        if (fn > m_f0) {
            m_x = xn;
            m_f = fn;
            m_worst_tet_at_x = false;
            m_ws.iterations = 1;
        }
    }

    // §3.2.1-3.2.2: iterate search direction + line search while the
    // objective (the worst function of the star) rises.
    void hill_climb() {
        // Trust radius of the linear models (§3.2.2): how far a step may go.
        // It shrinks to the accepted step when the line search had to halve
        // and grows when a full step was accepted.
        m_trust = 0.25 * m_s.length;
        int small_gains = 0;
        for (int iter = 0; iter < m_opt.max_iterations; ++iter) {
            if (m_f >= m_opt.sufficient_objective) break;
            const int num_candidates = search_directions();
            if (num_candidates == 0) break;  // every active hull contains the origin: optimal
            Vec3 xn;
            double fn = m_f;
            if (!line_search(num_candidates, xn, fn)) break;
            ++m_ws.iterations;
            const double gain = fn - m_f;
            m_x = xn;
            m_f = adopt_trial(m_s, m_x, m_ws, m_worst_tet);  // evaluate_trial stored the functions at x
            // Stop after two consecutive iterations with a small relative
            // gain (one may just be a poorly predicted step).
            if (gain < m_opt.min_improvement * std::abs(fn)) {
                if (++small_gains == 2) break;
            } else {
                small_gains = 0;
            }
        }
    }

    // §3.2.1: candidate search directions, one per active-set tolerance (3%,
    // 0.3%, ...): the min-norm point of the hull of the (projected, §3.2.4)
    // active gradients, each rated by the gain the linearized functions
    // predict (§3.2.2). Returns how many, best predicted gain first.
    int search_directions() {
        SmoothingWorkspace& ws = m_ws;
        const int n = static_cast<int>(ws.values.size());
        ws.slopes.resize(n);
        ws.live.resize(n);
        lowest_values(ws.values.data(), n, ws.lowest);
        const EnvelopeLines lines{ws.values.data(), ws.gradients.data(), n, ws.lowest, ws.slopes.data(), ws.live.data()};
        int num_candidates = 0;
        double tol = m_opt.active_set_tolerance;
        int previous = -1;
        // The widest active set, once; narrower ones are subsets of it.
        ws.near.clear();
        const double widest = m_f + tol * std::abs(m_f);
        for (int i = 0; i < n; ++i)
            if (ws.values[i] <= widest) ws.near.push_back(i);
        for (int level = 0; level < kToleranceLevels; ++level, tol *= 0.1) {
            const double threshold = level + 1 == kToleranceLevels ? m_f : m_f + tol * std::abs(m_f);
            ws.active.clear();
            for (int i : ws.near)
                if (ws.values[i] <= threshold) ws.active.push_back(project_vector(m_s, ws.gradients[i]));
            const int na = static_cast<int>(ws.active.size());
            if (na == previous) continue;  // the sets are nested: same size = same set
            previous = na;
            const Vec3 d = min_norm_point(ws.active.data(), na);
            if (d.squaredNorm() > 0.0) {
                Candidate& c = m_candidates[num_candidates++];
                c.d = d;
                c.alpha = envelope_step(lines, d, m_trust / d.norm(), c.gain);
                c.gain -= m_f;
            }
            if (na == 1) break;  // smaller tolerances give the same set
        }
        for (int i = 1; i < num_candidates; ++i)  // best predicted gain first (insertion sort, n <= 10)
            for (int j = i; j > 0 && m_candidates[j].gain > m_candidates[j - 1].gain; --j)
                std::swap(m_candidates[j], m_candidates[j - 1]);
        return num_candidates;
    }

    // §3.2.2: step to where the linearized minimum stops improving, halving
    // until the true minimum strictly improves; candidates in order.
    bool line_search(int num_candidates, Vec3& xn, double& fn) {
        const double min_step = 1e-12 * m_s.length;
        for (int c = 0; c < num_candidates; ++c) {
            const Vec3& d = m_candidates[c].d;
            const double dn = d.norm();
            double alpha = m_candidates[c].alpha;
            for (int h = 0; h <= m_opt.max_halvings; ++h) {
                xn = project_point(m_s, m_x + alpha * d);
                fn = evaluate_trial(m_qo, m_s, xn, m_ws, m_f, m_hint);
                if (fn > m_f) {
                    const double step = alpha * dn;
                    m_trust = h == 0 ? std::min(std::max(m_trust, 2.0 * step), m_s.length) : step;
                    return true;
                }
                alpha *= 0.5;
                if (alpha * dn < min_step) break;
            }
        }
        return false;
    }

    // Size limits (§6.2): the edges at v change. If the optimum violates
    // them, back off toward the start (halving the step) while the objective
    // still gains; at the start every edge trivially passes.
    bool within_size_limits() {
        const SizeLimits& limits = *m_ctx.size_limits;
        m_mesh.vertex_neighbors(m_v, m_ws.neighbors);
        if (move_within_limits(m_mesh, limits, m_v, m_x, m_ws.neighbors)) return true;
        const double floor = m_f0 + accepted_gain();
        Vec3 step = m_x - m_s.x0;
        for (int k = 0; k < 12; ++k) {
            step *= 0.5;
            const Vec3 xk = project_point(m_s, m_s.x0 + step);
            if (xk == m_s.x0) break;
            if (!move_within_limits(m_mesh, limits, m_v, xk, m_ws.neighbors)) continue;
            const double fk = evaluate_objective(m_qo, m_s, xk, m_ws, floor, m_hint);
            if (!(fk > floor)) break;
            if (!star_valid(xk, m_ws)) continue;
            m_x = xk;
            m_f = fk;
            m_worst_tet_at_x = false;
            return true;
        }
        limits.count_rejection();
        return false;
    }

    // Hausdorff mode: the search knows nothing of the bound, so its optimum
    // may leave the surface farther than ε behind. Back off toward the start
    // (halving the step) while the objective still gains: first until the
    // vertex itself is within ε of the reference (one distance query, a
    // necessary condition), then while the whole proof of the bound fails.
    bool move_within_bound() {
        const SurfaceBound& bound = *m_ctx.surface_bound;
        const double floor = m_f0 + accepted_gain();
        int proofs = 0;
        for (int k = 0; k < kBoundBackoffSteps; ++k) {
            if (k > 0 && !back_off(floor)) return false;
            if (bound.reference->distance(m_x) > bound.eps) continue;
            if (m_s.feature_a != kNone && bound.features && bound.features->distance(m_x) > bound.eps) continue;
            if (move()) return true;
            if (++proofs == kBoundProofs) return false;
        }
        return false;
    }

    // Halves the step from x0; false once the objective no longer gains.
    bool back_off(double floor) {
        for (;;) {
            const Vec3 xk = project_point(m_s, m_s.x0 + 0.5 * (m_x - m_s.x0));
            if (xk == m_s.x0 || xk == m_x) return false;
            const double fk = evaluate_objective(m_qo, m_s, xk, m_ws, floor, m_hint);
            if (!(fk > floor)) return false;
            m_x = xk;
            m_f = fk;
            m_worst_tet_at_x = false;
            if (!star_valid(m_x, m_ws)) continue;
            // Edge lengths are convex in x: a maximum holds between two
            // points that keep it, a minimum need not.
            if (m_ctx.size_limits) {
                m_mesh.vertex_neighbors(m_v, m_ws.neighbors);
                if (!move_within_limits(m_mesh, *m_ctx.size_limits, m_v, m_x, m_ws.neighbors)) continue;
            }
            return true;
        }
    }

    static constexpr int kBoundBackoffSteps = 8;
    static constexpr int kBoundProofs = 3;

    // The move as a transaction: the spire guard and the caller's test see
    // the moved star; either fails → rolled back.
    bool move() {
        const double spire_ref = spire_reference(m_mesh, m_ws.star, m_ctx);
        const SurfaceSnapshot surface = surface_snapshot(m_mesh, m_ws.star, m_ctx);
        const Checkpoint cp = m_mesh.checkpoint();
        m_mesh.move_vertex(m_v, m_x);
        if (!spire_guard_holds(m_mesh, m_ws.star, spire_ref, m_ctx) ||
            !surface_bound_holds(m_mesh, m_ws.star, surface, m_ctx) ||
            (m_s.feature_a != kNone && !feature_line_moved_within_bound()) ||
            (m_ctx.accept && !m_ctx.accept(m_mesh, m_ws.star))) {
            m_mesh.rollback(cp);
            return false;
        }
        m_mesh.commit(cp);
        m_ws.objective_after = m_f;
        // evaluate_functions found the same minimum at x as tet_quality would.
        m_ws.worst_tet_after = m_worst_tet_at_x ? m_worst_tet : worst_tet_quality(m_qo, m_x, m_ws);
        return true;
    }

    bool feature_line_moved_within_bound() const {
        const Vec3 &a = m_mesh.point(m_s.feature_a), &b = m_mesh.point(m_s.feature_b), &x = m_mesh.point(m_v);
        std::vector<Segment3> ring;
        feature_ring(m_mesh, m_s.feature_a, m_v, m_ctx.surface_bound, ring);
        feature_ring(m_mesh, m_s.feature_b, m_v, m_ctx.surface_bound, ring);
        return feature_lines_hold({{a, m_s.x0}, {m_s.x0, b}}, {{a, x}, {x, b}}, ring, m_ctx);
    }

    TetMesh& m_mesh;
    const VertexId m_v;
    const SmoothingOptions& m_opt;
    const OpContext& m_ctx;
    const QualityOptions& m_qo;
    SmoothingWorkspace& m_ws;
    const Setup& m_s;
    Vec3 m_x;              // the current point
    double m_f0 = 0.0;     // objective at x0
    double m_f = 0.0;      // objective at m_x
    double m_worst_tet = 0.0;     // worst tet quality at m_x while m_worst_tet_at_x
    bool m_worst_tet_at_x = true;
    double m_trust = 0.0;  // trust radius of the linear models
    int m_hint = -1;       // the function that decided the last evaluation (a shortcut for the next)
    Candidate m_candidates[kToleranceLevels];
};

}  // namespace

bool smooth_vertex(TetMesh& mesh, VertexId v, const SmoothingOptions& opt, const OpContext& ctx,
                   SmoothingWorkspace& ws) {
    ws.moved = false;
    ws.iterations = 0;
    ws.objective_before = ws.objective_after = 0.0;
    ws.worst_tet_before = ws.worst_tet_after = 0.0;
    const bool star_known = ws.star_of == v;
    ws.star_of = kNone;
    if (!vertex_movable(mesh, v, opt.boundary)) {
        ws.star.clear();
        return false;
    }
    const auto t_start = std::chrono::steady_clock::now();
    OpCounter* counter = ctx.stats ? &(*ctx.stats)[OpKind::smoothing] : nullptr;
    if (counter) ++counter->attempts;
    auto finish = [&](bool moved) {
        if (counter) {
            if (moved) ++counter->successes;
            counter->seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
        }
        ws.moved = moved;
        return moved;
    };
    if (!star_known) mesh.vertex_star(v, ws.star);
    if (ws.star.empty()) return finish(false);
    gather_star(mesh, v, ws);
    if (star_kernel_applies(ctx.quality)) ws.faces.assign(ws.opposite);
    Setup s;
    if (!setup_vertex(mesh, v, opt, ws, s, &ctx.quality, ctx.surface_bound)) return finish(false);
    size_function_arrays(ws);
    return finish(VertexSmoother(mesh, v, opt, ctx, ws, s).run());
}

OpOutcome smooth_vertex(TetMesh& mesh, VertexId v, const SmoothingOptions& opt, const OpContext& ctx) {
    SmoothingWorkspace ws;
    OpOutcome out;
    if (smooth_vertex(mesh, v, opt, ctx, ws)) {
        out.changed = true;
        out.created = std::move(ws.star);
    }
    return out;
}

}  // namespace remesh

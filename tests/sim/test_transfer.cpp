// The remeshing coupling point: Simulation::apply_remesh with hand-made
// transfer maps (a 1-4 split of one tet, where the exact P0/P1 transfers are
// known), conservation, the diffusion measure, and a hook that remeshes
// during a run.
#include <catch2/catch.hpp>

#include "support/test_support.hpp"

#include <elastic_sim/simulation.hpp>

#include <Eigen/Dense>

#include <cmath>

using namespace elastic_sim;

namespace {

SimulationOptions options() {
    SimulationOptions o;
    o.gravity = Vec3::Zero();
    o.solver.linear_solver = LinearSolverKind::direct;
    o.solver.newton_tolerance = 1e-9;
    return o;
}

/// A non-affine deformation with some velocity.
void deform(Simulation& sim) {
    SimState& s = sim.mutable_state();
    for (int i = 0; i < s.num_vertices(); ++i) {
        const Vec3 X = s.x_initial.segment<3>(3 * i);
        s.x.segment<3>(3 * i) = Vec3(X.x() * (1.0 + 0.2 * X.y()), X.y() + 0.1 * X.z() * X.z(), 0.9 * X.z());
        s.v.segment<3>(3 * i) = Vec3(0.1 * X.y(), -0.2, 0.3 * X.x());
    }
}

/// Splits tet `t` at its centroid; weights for the children of `t` may mix in
/// another tet `mix` with weight w (to exercise averaging).
RemeshUpdate split_tet(const SimState& s, int t, int mix = -1, double w = 0.0) {
    RemeshUpdate up;
    const int n = s.num_vertices(), nt = s.num_tets();
    for (int i = 0; i < n; ++i) {
        up.mesh.points.push_back(s.position(i));
        up.transfer.vertex_weights.emplace_back(i, i, 1.0);
    }
    const auto tv = s.tets[t];
    Vec3 c = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
        c += 0.25 * s.position(tv[k]);
        up.transfer.vertex_weights.emplace_back(n, tv[k], 0.25);
    }
    up.mesh.points.push_back(c);
    int j = 0;
    for (int u = 0; u < nt; ++u) {
        if (u == t) continue;
        up.mesh.tets.push_back(s.tets[u]);
        up.transfer.tet_weights.emplace_back(j++, u, 1.0);
        up.changed_tets.push_back(0);
    }
    for (int f = 0; f < 4; ++f) {
        remesh::TetVertices child = tv;
        child[f] = n;  // replacing one vertex by the centroid keeps the orientation
        up.mesh.tets.push_back(child);
        if (mix >= 0) {
            up.transfer.tet_weights.emplace_back(j, t, 1.0 - w);
            up.transfer.tet_weights.emplace_back(j, mix, w);
        } else {
            up.transfer.tet_weights.emplace_back(j, t, 1.0);
        }
        up.changed_tets.push_back(1);
        ++j;
    }
    return up;
}

double rest_volume(const SimState& s) {
    double v = 0.0;
    for (const TetRest& r : s.rest) v += r.volume;
    return v;
}

}  // namespace

TEST_CASE("rest metric transfer reproduces the rest shape up to rotation", "[sim]") {
    const Mat3 Dm = (Mat3() << 1, 0.2, 0.1, 0, 0.9, 0.3, 0.1, 0, 1.2).finished();
    const Mat3 Ds = (Mat3() << 1.3, 0.1, -0.2, 0.2, 0.8, 0.1, 0.0, 0.3, 1.1).finished();
    const Mat3 F = Ds * Dm.inverse();
    const Mat3 B = (F * F.transpose()).inverse();  // F⁻ᵀF⁻¹
    const TetRest r = rest_from_metric(Ds, B);
    CHECK(r.volume == Approx(Dm.determinant() / 6.0).epsilon(1e-12));
    const Mat3 F2 = Ds * r.Dm_inv;
    // Same stretch: FᵀF differs by a rotation of the rest frame, FFᵀ is equal.
    CHECK((F2 * F2.transpose() - F * F.transpose()).norm() <= 1e-12);
}

TEST_CASE("apply_remesh: a 1-4 split carries the state exactly", "[sim]") {
    Simulation sim(remesh::test::kuhn_cube(3), options());
    deform(sim);
    const double e_before = sim.energies().elastic, vol_before = rest_volume(sim.state());
    const Vec3 p_before = sim.momentum();
    const int t = 40;
    const double J_parent = sim.deformation_gradient(t).determinant();
    const int nt = sim.state().num_tets();
    const TransferReport rep = sim.apply_remesh(split_tet(sim.state(), t));
    const SimState& s = sim.state();
    REQUIRE(s.num_tets() == nt + 3);
    CHECK(rep.elastic_energy_before == Approx(e_before).epsilon(1e-12));
    CHECK(rep.elastic_energy_after == Approx(e_before).epsilon(1e-12));
    CHECK(rep.metric_l2_change <= 1e-12);
    CHECK(rep.rest_volume_error <= 1e-13);
    CHECK(std::abs(rest_volume(s) - vol_before) <= 1e-13 * vol_before);
    CHECK((sim.momentum() - p_before).norm() <= 1e-12 * p_before.norm());
    for (int j = nt - 1; j < nt + 3; ++j) CHECK(sim.deformation_gradient(j).determinant() == Approx(J_parent).epsilon(1e-12));
    for (int j = 0; j < s.num_tets(); ++j) CHECK(s.remeshed[j] == (j >= nt - 1 ? 1 : 0));
    // The new topology steps (symbolic analysis redone) without inverting.
    for (int k = 0; k < 5; ++k) REQUIRE(sim.step().converged);
    CHECK(sim.min_J() > 0.0);
    CHECK((sim.momentum() - p_before).norm() <= 1e-9 * p_before.norm());
}

TEST_CASE("apply_remesh: rest positions rebuild the parent's rest shape exactly, the averaged metric diffuses", "[sim]") {
    // The weights mix in another tet's (different) strain. With the default
    // RestTransfer::rest_positions the children get the exact rest images of
    // the split (the centroid's rest position is the rest centroid), so no
    // strain is averaged and no energy appears or vanishes.
    Simulation pos(remesh::test::kuhn_cube(3), options());
    deform(pos);
    const double e_before = pos.energies().elastic;
    const double J_parent = pos.deformation_gradient(40).determinant();
    const TransferReport rp = pos.apply_remesh(split_tet(pos.state(), 40, 100, 0.5));
    CHECK(rp.rest_from_positions == 4);
    CHECK(rp.rest_from_metric == 0);
    CHECK(rp.elastic_energy_after == Approx(e_before).epsilon(1e-12));
    CHECK(rp.rest_volume_error <= 1e-13);
    const int nt = pos.state().num_tets();
    for (int j = nt - 4; j < nt; ++j) CHECK(pos.deformation_gradient(j).determinant() == Approx(J_parent).epsilon(1e-12));

    // Averaging the metric (RestTransfer::rest_metric) changes the state.
    SimulationOptions o = options();
    o.rest_transfer = RestTransfer::rest_metric;
    Simulation sim(remesh::test::kuhn_cube(3), o);
    deform(sim);
    const TransferReport rep = sim.apply_remesh(split_tet(sim.state(), 40, 100, 0.5));
    CHECK(rep.rest_from_metric == 0);  // counted for rest_positions only
    CHECK(rep.metric_l2_change > 1e-4);
    CHECK(std::abs(rep.elastic_energy_after - rep.elastic_energy_before) > 1e-6 * rep.elastic_energy_before);
    CHECK(rep.rest_volume_error <= 1e-3);
    CHECK(sim.min_J() > 0.0);

    // Under a rigid rotation every tet is unstrained: averaging stays exact
    // (the rest metric is rotation free), so no energy appears.
    Simulation rigid(remesh::test::kuhn_cube(3), o);
    SimState& s = rigid.mutable_state();
    const Mat3 R = Eigen::AngleAxisd(1.1, Vec3(1, 2, 0.5).normalized()).toRotationMatrix();
    for (int i = 0; i < s.num_vertices(); ++i) s.x.segment<3>(3 * i) = R * s.x_initial.segment<3>(3 * i);
    const TransferReport r2 = rigid.apply_remesh(split_tet(rigid.state(), 40, 100, 0.5));
    CHECK(r2.metric_l2_change <= 1e-12);
    CHECK(std::abs(r2.elastic_energy_after) <= 1e-9);
}

TEST_CASE("a remesh hook is called after every step and may replace the mesh", "[sim]") {
    struct SplitOnce : RemeshHook {
        int calls = 0;
        std::optional<RemeshUpdate> after_step(const SimState& s) override {
            ++calls;
            if (calls != 2) return std::nullopt;
            RemeshUpdate up = split_tet(s, 10);
            up.remeshed_volume = 1.0;
            return up;
        }
    };
    SimulationOptions o = options();
    o.gravity = Vec3(0, 0, -9.81);
    Plane ground;
    ground.name = "ground";
    ground.point = Keyframes3::constant(Vec3(0, 0, -0.02));
    o.planes.push_back(ground);
    Simulation sim(remesh::test::kuhn_cube(3), o);
    auto hook = std::make_shared<SplitOnce>();
    sim.set_remesh_hook(hook);
    const int nt = sim.state().num_tets();
    for (int k = 0; k < 6; ++k) {
        const StepReport r = sim.step();
        CHECK(r.remeshed == (k == 1));
        if (k == 1) CHECK(r.remeshed_volume == 1.0);
        REQUIRE(sim.min_J() > 0.0);
    }
    CHECK(hook->calls == 6);
    CHECK(sim.state().num_tets() == nt + 3);
    CHECK(sim.state().mesh.num_tets() == nt + 3);
}

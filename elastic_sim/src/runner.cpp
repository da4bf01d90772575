/// @file runner.cpp
/// @brief The scene runner: stepping, per-step measurement and output files.
#include <elastic_sim/dynamic_remesh_hook.hpp>
#include <elastic_sim/runner.hpp>

#include <remesh/error.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/predicates.hpp>
#include <remesh/quality.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace elastic_sim {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double now_seconds() {
    using clock = std::chrono::steady_clock;
    return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

/// Per-tet output fields.
struct TetFields {
    std::vector<double> min_dihedral, max_dihedral, quality, J, strain, volume, rest_volume;
};

/// Per-tet quality and strain; fills stats' mesh measures.
void tet_fields(const Simulation& sim, StepStats& st, TetFields* out) {
    const SimState& s = sim.state();
    const int nt = s.num_tets();
    if (out) {
        for (auto* v : {&out->min_dihedral, &out->max_dihedral, &out->quality, &out->J, &out->strain, &out->volume, &out->rest_volume})
            v->resize(nt);
    }
    st.min_dihedral = 180.0;
    st.max_dihedral = 0.0;
    st.inverted = 0;
    st.min_J = std::numeric_limits<double>::infinity();
    st.max_J = -std::numeric_limits<double>::infinity();
    st.tets = nt;
    for (int t = 0; t < nt; ++t) {
        const auto& v = s.tets[t];
        const Vec3 a = s.position(v[0]), b = s.position(v[1]), c = s.position(v[2]), d = s.position(v[3]);
        const remesh::TetMeasures m = remesh::tet_measures(a, b, c, d);
        const double lo = *std::min_element(m.dihedral.begin(), m.dihedral.end()) * kRadToDeg;
        const double hi = *std::max_element(m.dihedral.begin(), m.dihedral.end()) * kRadToDeg;
        st.min_dihedral = std::min(st.min_dihedral, lo);
        st.max_dihedral = std::max(st.max_dihedral, hi);
        if (remesh::orient3d(a, b, c, d) <= 0) ++st.inverted;
        const Mat3 F = sim.deformation_gradient(t);
        const double J = F.determinant();
        st.min_J = std::min(st.min_J, J);
        st.max_J = std::max(st.max_J, J);
        if (out) {
            out->min_dihedral[t] = lo;
            out->max_dihedral[t] = hi;
            out->quality[t] = m.biased_min_sine;
            out->J[t] = J;
            out->strain[t] = (0.5 * (F.transpose() * F - Mat3::Identity())).norm();  // ‖Green strain‖
            out->volume[t] = m.volume;
            out->rest_volume[t] = s.rest[t].volume;
        }
    }
}

void body_measures(const Simulation& sim, StepStats& st) {
    const SimState& s = sim.state();
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo, c = Vec3::Zero();
    for (int i = 0; i < s.num_vertices(); ++i) {
        lo = lo.cwiseMin(s.position(i));
        hi = hi.cwiseMax(s.position(i));
        c += s.mass(i) * s.position(i);
    }
    st.extent = hi - lo;
    st.center_of_mass = c / s.mass.sum();
    st.momentum = sim.momentum();
    st.energy = sim.energies();
}

/// Artificial-diffusion measure for ball scenes (§9.4, Figs. 9.8/9.9): the
/// largest distance of a boundary vertex from the sphere of the initial mean
/// radius about the current centre of mass, divided by that radius.
double sphere_deviation(const Simulation& sim, double radius0) {
    const SimState& s = sim.state();
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < s.num_vertices(); ++i) c += s.mass(i) * s.position(i);
    c /= s.mass.sum();
    double dev = 0.0;
    for (const auto& f : s.boundary)
        for (int k = 0; k < 3; ++k) dev = std::max(dev, std::abs((s.position(f.v[k]) - c).norm() - radius0));
    return dev / radius0;
}

double mean_boundary_radius(const Simulation& sim) {
    const SimState& s = sim.state();
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < s.num_vertices(); ++i) c += s.mass(i) * s.position(i);
    c /= s.mass.sum();
    double r = 0.0;
    long n = 0;
    for (const auto& f : s.boundary)
        for (int k = 0; k < 3; ++k, ++n) r += (s.position(f.v[k]) - c).norm();
    return n ? r / n : 1.0;
}

double total_volume(const Simulation& sim) {
    double v = 0.0;
    const SimState& s = sim.state();
    for (const auto& t : s.tets) v += edge_matrix(s.position(t[0]), s.position(t[1]), s.position(t[2]), s.position(t[3])).determinant() / 6.0;
    return v;
}

std::string frame_name(long step) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "step_%05ld.vtu", step);
    return buf;
}

void write_frame(const std::string& path, const Simulation& sim, const TetFields& f) {
    const SimState& s = sim.state();
    remesh::MeshData d;
    d.tets = s.tets;
    d.points.resize(s.num_vertices());
    for (int i = 0; i < s.num_vertices(); ++i) d.points[i] = s.position(i);
    std::vector<double> remeshed(s.remeshed.begin(), s.remeshed.end());
    remeshed.resize(s.num_tets(), 0.0);
    const std::vector<remesh::NamedArray> cells = {
        {"min_dihedral_deg", 1, f.min_dihedral}, {"max_dihedral_deg", 1, f.max_dihedral}, {"quality", 1, f.quality},
        {"J", 1, f.J},       {"strain", 1, f.strain},  {"volume", 1, f.volume},
        {"rest_volume", 1, f.rest_volume},         {"remeshed", 1, remeshed}};
    std::vector<double> vel(s.v.data(), s.v.data() + s.v.size());
    const Eigen::VectorXd disp_v = s.x - s.x_initial;
    std::vector<double> disp(disp_v.data(), disp_v.data() + disp_v.size());
    std::vector<double> constrained(s.num_vertices(), 0.0), contact(s.num_vertices(), 0.0);
    for (int i = 0; i < s.num_vertices(); ++i) constrained[i] = sim.is_prescribed(i, s.time) ? 1.0 : 0.0;
    for (const Plane& p : sim.options().planes) {
        if (!p.active(s.time)) continue;
        const Vec3 q = p.point.at(s.time);
        for (int i = 0; i < s.num_vertices(); ++i)
            if (p.normal.dot(q - s.position(i)) > 0.0) contact[i] = 1.0;
    }
    const std::vector<remesh::NamedArray> points = {
        {"velocity", 3, vel}, {"displacement", 3, disp}, {"constrained", 1, constrained}, {"contact", 1, contact}};
    remesh::write_vtu(path, d, cells, points);
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& frames) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp);
        out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n";
        out << std::setprecision(17);
        for (const auto& [t, file] : frames)
            out << "    <DataSet timestep=\"" << t << "\" group=\"\" part=\"0\" file=\"" << file << "\"/>\n";
        out << "  </Collection>\n</VTKFile>\n";
        if (!out) throw remesh::IoError(path, 0, "cannot write the collection file");
    }
    fs::rename(tmp, path);
}

const char* kStepsHeader =
    "step,time,min_dihedral,max_dihedral,inverted,tets,remeshed_volume_step,remeshed_volume_cumulative,energy,"
    "newton_iterations,sim_seconds,remesh_seconds";
const char* kPhysicsHeader =
    "step,time,kinetic,elastic,gravity,contact,momentum_x,momentum_y,momentum_z,com_x,com_y,com_z,extent_x,extent_y,"
    "extent_z,min_J,max_J,substeps,converged,linear_iterations,energy_evaluations,prescribed_error,"
    "transfer_energy_change,transfer_metric_l2,rest_from_positions,rest_from_metric";

void write_rows(std::ofstream& steps, std::ofstream& physics, const StepStats& s) {
    const StepReport& r = s.report;
    steps << s.step << ',' << s.time << ',' << s.min_dihedral << ',' << s.max_dihedral << ',' << s.inverted << ',' << s.tets
          << ',' << s.remeshed_volume_step << ',' << s.remeshed_volume_cumulative << ',' << s.energy.total() << ','
          << r.newton_iterations << ',' << r.seconds << ',' << r.remesh_seconds << '\n';
    physics << s.step << ',' << s.time << ',' << s.energy.kinetic << ',' << s.energy.elastic << ',' << s.energy.gravity << ','
            << s.energy.contact << ',' << s.momentum.x() << ',' << s.momentum.y() << ',' << s.momentum.z() << ','
            << s.center_of_mass.x() << ',' << s.center_of_mass.y() << ',' << s.center_of_mass.z() << ',' << s.extent.x()
            << ',' << s.extent.y() << ',' << s.extent.z() << ',' << s.min_J << ',' << s.max_J << ',' << r.substeps << ','
            << (r.converged ? 1 : 0) << ',' << r.linear_iterations << ',' << r.energy_evaluations << ','
            << r.prescribed_error << ',' << (r.transfer.elastic_energy_after - r.transfer.elastic_energy_before) << ','
            << r.transfer.metric_l2_change << ',' << r.transfer.rest_from_positions << ',' << r.transfer.rest_from_metric << '\n';
    steps.flush();
    physics.flush();
}

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::shared_ptr<RemeshHook> make_remesh_hook(const Scene& scene, const std::string& mode) {
    if (mode == "none") return std::make_shared<NullRemeshHook>();
    if (mode == "static" || mode == "dynamic") {
        remesh::DynamicOptions o;
        o.min_dihedral = scene.remesh.min_dihedral;
        o.max_dihedral = scene.remesh.max_dihedral;
        // §9.4: the static comparison runs the static schedule until the bounds hold.
        o.schedule = mode == "static" ? remesh::DynamicSchedule::static_until_bounds : remesh::DynamicSchedule::dynamic;
        const std::string& b = scene.remesh.boundary;
        o.boundary.mode = b == "fixed" ? remesh::BoundaryMode::fixed
                     : b == "constrained" ? remesh::BoundaryMode::constrained
                                          : remesh::BoundaryMode::quadric;  // a deforming body's faces are not flat
        o.operations.smoothing = scene.remesh.smoothing;
        o.operations.boundary_insertion = scene.remesh.boundary_insertion;
        return std::make_shared<DynamicRemeshHook>(o);
    }
    throw SceneError(scene.file, "remesh.mode", "'" + mode + "' is not one of: none, static, dynamic");
}

StepStats measure(const Simulation& sim) {
    StepStats st;
    st.step = sim.state().step;
    st.time = sim.state().time;
    tet_fields(sim, st, nullptr);
    body_measures(sim, st);
    return st;
}

RunSummary run_scene(const Scene& scene, const RunOptions& opt) {
    const double wall0 = now_seconds();
    const remesh::MeshData mesh = build_scene_mesh(scene);
    Simulation sim(mesh, resolve_prescribed(scene, mesh));
    sim.set_remesh_hook(make_remesh_hook(scene, opt.remesh.value_or(scene.remesh.mode)));
    const double radius0 = mean_boundary_radius(sim);
    const long total = opt.steps.value_or(scene.steps());

    std::ofstream steps_csv, physics_csv;
    const fs::path out(opt.out_dir);
    std::vector<std::pair<double, std::string>> frames;
    const bool vtu = opt.write_files && scene.output.vtu;
    if (opt.write_files) {
        std::error_code ec;
        fs::create_directories(out / "frames", ec);
        if (ec) throw remesh::IoError(opt.out_dir, 0, "cannot create the output directory: " + ec.message());
        steps_csv.open(out / "steps.csv");
        physics_csv.open(out / "physics.csv");
        if (!steps_csv || !physics_csv) throw remesh::IoError(opt.out_dir, 0, "cannot create the CSV files");
        steps_csv << std::setprecision(12) << kStepsHeader << '\n';
        physics_csv << std::setprecision(12) << kPhysicsHeader << '\n';
    }
    RunSummary sum;
    sum.scene = scene.name;
    sum.steps = total;
    sum.vertices = sim.state().num_vertices();
    sum.tets = sim.state().num_tets();
    const Vec3 up = scene.options.gravity.norm() > 0.0 ? Vec3(-scene.options.gravity.normalized()) : Vec3::UnitZ();
    double cumulative = 0.0;
    long newton_total = 0;
    auto record = [&](StepStats st) {
        TetFields f;
        const bool frame = vtu && st.step % scene.output.every == 0;
        tet_fields(sim, st, frame ? &f : nullptr);
        body_measures(sim, st);
        if (frame) {
            const std::string name = "frames/" + frame_name(st.step);
            write_frame((out / name).string(), sim, f);
            frames.emplace_back(st.time, name);
        }
        if (opt.write_files) write_rows(steps_csv, physics_csv, st);
        if (opt.progress) opt.progress(st, total);
        sum.history.push_back(st);
    };
    auto finish_pvd = [&]() {
        if (vtu) write_pvd((out / (scene.name + ".pvd")).string(), frames);
    };
    try {
        StepStats st0;
        record(st0);
        for (long k = 0; k < total; ++k) {
            StepStats st;
            st.report = sim.step();
            st.step = sim.state().step;
            st.time = sim.state().time;
            const double vol = total_volume(sim);
            st.remeshed_volume_step = vol > 0.0 ? st.report.remeshed_volume / vol : 0.0;
            cumulative += st.remeshed_volume_step;
            st.remeshed_volume_cumulative = cumulative;
            newton_total += st.report.newton_iterations;
            record(st);
        }
    } catch (...) {
        finish_pvd();
        throw;
    }
    finish_pvd();

    // Summary.
    const StepStats& first = sum.history.front();
    const StepStats& last = sum.history.back();
    sum.min_dihedral = 180.0;
    sum.min_J = std::numeric_limits<double>::infinity();
    sum.min_extent = first.extent;
    double lowest = std::numeric_limits<double>::infinity();
    std::size_t lowest_at = 0;
    for (std::size_t k = 0; k < sum.history.size(); ++k) {
        const StepStats& s = sum.history[k];
        sum.min_dihedral = std::min(sum.min_dihedral, s.min_dihedral);
        sum.max_dihedral = std::max(sum.max_dihedral, s.max_dihedral);
        sum.max_inverted = std::max(sum.max_inverted, s.inverted);
        sum.min_J = std::min(sum.min_J, s.min_J);
        sum.min_extent = sum.min_extent.cwiseMin(s.extent);
        sum.sim_seconds += s.report.seconds;
        sum.remesh_seconds += s.report.remesh_seconds;
        sum.max_newton_iterations = std::max(sum.max_newton_iterations, s.report.newton_iterations);
        sum.max_prescribed_error = std::max(sum.max_prescribed_error, s.report.prescribed_error);
        if (k > 0 && !s.report.converged) ++sum.unconverged_steps;
        if (k > 0) sum.substeps += s.report.substeps - 1;
        const double h = s.center_of_mass.dot(up);
        if (h < lowest) {
            lowest = h;
            lowest_at = k;
        }
    }
    sum.min_com_along_gravity = lowest;
    sum.rebound_com_along_gravity = lowest;
    for (std::size_t k = lowest_at; k < sum.history.size(); ++k)
        sum.rebound_com_along_gravity = std::max(sum.rebound_com_along_gravity, sum.history[k].center_of_mass.dot(up));
    sum.initial_extent = first.extent;
    sum.final_extent = last.extent;
    sum.initial_com = first.center_of_mass;
    sum.final_com = last.center_of_mass;
    sum.initial_energy = first.energy.total();
    sum.final_energy = last.energy.total();
    sum.remeshed_volume_cumulative = cumulative;
    sum.sphere_deviation = sphere_deviation(sim, radius0);
    sum.mean_newton_iterations = total > 0 ? double(newton_total) / total : 0.0;
    sum.steps_per_second = sum.sim_seconds > 0.0 ? total / sum.sim_seconds : 0.0;
    sum.wall_seconds = now_seconds() - wall0;
    if (opt.write_files) {
        std::ofstream js(out / "summary.json");
        js << summary_to_json(sum) << '\n';
        if (!js) throw remesh::IoError((out / "summary.json").string(), 0, "cannot write");
    }
    return sum;
}

std::string summary_to_json(const RunSummary& s) {
    nlohmann::json j;
    j["scene"] = s.scene;
    j["steps"] = s.steps;
    j["vertices"] = s.vertices;
    j["tets"] = s.tets;
    j["wall_seconds"] = s.wall_seconds;
    j["sim_seconds"] = s.sim_seconds;
    j["remesh_seconds"] = s.remesh_seconds;
    j["steps_per_second"] = s.steps_per_second;
    j["mean_newton_iterations"] = s.mean_newton_iterations;
    j["max_newton_iterations"] = s.max_newton_iterations;
    j["unconverged_steps"] = s.unconverged_steps;
    j["extra_substeps"] = s.substeps;
    j["min_dihedral"] = s.min_dihedral;
    j["max_dihedral"] = s.max_dihedral;
    j["max_inverted"] = s.max_inverted;
    j["min_J"] = s.min_J;
    j["max_prescribed_error"] = s.max_prescribed_error;
    j["initial_energy"] = s.initial_energy;
    j["final_energy"] = s.final_energy;
    j["remeshed_volume_cumulative"] = s.remeshed_volume_cumulative;
    j["initial_extent"] = vec_json(s.initial_extent);
    j["min_extent"] = vec_json(s.min_extent);
    j["final_extent"] = vec_json(s.final_extent);
    j["initial_com"] = vec_json(s.initial_com);
    j["final_com"] = vec_json(s.final_com);
    j["min_com_height"] = s.min_com_along_gravity;
    j["rebound_com_height"] = s.rebound_com_along_gravity;
    j["sphere_deviation_final"] = s.sphere_deviation;
    return j.dump(2);
}

}  // namespace elastic_sim

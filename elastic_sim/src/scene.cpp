/// @file scene.cpp
/// @brief Scene file parsing with key-path error messages, mesh placement and
/// selection of prescribed vertices.
#include <elastic_sim/scene.hpp>

#include <remesh/dynamic.hpp>
#include <remesh/error.hpp>
#include <remesh/improve.hpp>
#include <remesh/mesh_generators.hpp>
#include <remesh/mesh_io.hpp>
#include <remesh/tet_mesh.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace elastic_sim {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const double kPi = 3.14159265358979323846;

const char* type_name(const json& j) {
    switch (j.type()) {
        case json::value_t::null: return "null";
        case json::value_t::boolean: return "a boolean";
        case json::value_t::string: return "a string";
        case json::value_t::array: return "an array";
        case json::value_t::object: return "an object";
        default: return "a number";
    }
}

/// A JSON value with its key path, for error messages.
struct Node {
    const json& j;
    std::string path;
    const std::string& file;

    [[noreturn]] void fail(const std::string& problem) const { throw SceneError(file, path, problem); }
    // Checked here rather than by json::at, whose out_of_range exception
    // would name neither the file nor the key path.
    Node child(const std::string& key) const {
        if (!j.is_object()) fail(std::string("expected an object, got ") + type_name(j));
        if (!j.contains(key)) fail("missing key \"" + key + "\"");
        return {j.at(key), path.empty() ? key : path + "." + key, file};
    }
    Node item(std::size_t i) const {
        if (!j.is_array()) fail(std::string("expected an array, got ") + type_name(j));
        if (i >= j.size()) fail("expected at least " + std::to_string(i + 1) + " items, got " + std::to_string(j.size()));
        return {j.at(i), path + "[" + std::to_string(i) + "]", file};
    }
    bool has(const std::string& key) const { return j.contains(key); }

    void expect_object(const std::set<std::string>& allowed) const {
        if (!j.is_object()) fail(std::string("expected an object, got ") + type_name(j));
        for (auto it = j.begin(); it != j.end(); ++it)
            if (!allowed.count(it.key())) {
                std::string list;
                for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
                Node{it.value(), path.empty() ? it.key() : path + "." + it.key(), file}.fail("unknown key (expected one of: " + list + ")");
            }
    }
    double number() const {
        if (!j.is_number()) fail(std::string("expected a number, got ") + type_name(j));
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        return v;
    }
    double positive() const {
        const double v = number();
        if (!(v > 0.0)) fail("must be > 0, got " + j.dump());
        return v;
    }
    double non_negative() const {
        const double v = number();
        if (!(v >= 0.0)) fail("must be >= 0, got " + j.dump());
        return v;
    }
    int integer(int lo, int hi) const {
        if (!j.is_number_integer()) fail(std::string("expected an integer, got ") + (j.is_number() ? j.dump() : type_name(j)));
        const long long v = j.get<long long>();
        if (v < lo || v > hi) fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + j.dump());
        return static_cast<int>(v);
    }
    bool boolean() const {
        if (!j.is_boolean()) fail(std::string("expected true or false, got ") + type_name(j));
        return j.get<bool>();
    }
    std::string string() const {
        if (!j.is_string()) fail(std::string("expected a string, got ") + type_name(j));
        return j.get<std::string>();
    }
    std::string choice(const std::vector<std::string>& options) const {
        const std::string s = string();
        if (std::find(options.begin(), options.end(), s) == options.end()) {
            std::string list;
            for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
            fail("'" + s + "' is not one of: " + list);
        }
        return s;
    }
    std::size_t array(std::size_t min_size = 0) const {
        if (!j.is_array()) fail(std::string("expected an array, got ") + type_name(j));
        if (j.size() < min_size) fail("expected at least " + std::to_string(min_size) + " entries");
        return j.size();
    }
    Vec3 vec3() const {
        if (!j.is_array() || j.size() != 3) fail(std::string("expected an array of 3 numbers, got ") + (j.is_array() ? "an array of " + std::to_string(j.size()) : type_name(j)));
        return Vec3(item(0).number(), item(1).number(), item(2).number());
    }
    Vec3 unit_vec3() const {
        const Vec3 v = vec3();
        if (!(v.norm() > 1e-12)) fail("must be a nonzero vector");
        return v.normalized();
    }
    /// Keyframes [[t, value], ...] with strictly increasing t.
    template <int N, class F>
    Keyframes<N> keyframes(F value) const {
        Keyframes<N> k;
        const std::size_t n = array(1);
        for (std::size_t i = 0; i < n; ++i) {
            const Node e = item(i);
            if (!e.j.is_array() || e.j.size() != 2) e.fail("expected a keyframe [time, value]");
            const double t = e.item(0).number();
            if (!k.times.empty() && !(t > k.times.back())) e.item(0).fail("keyframe times must increase strictly");
            k.times.push_back(t);
            k.values.push_back(value(e.item(1)));
        }
        return k;
    }
    Keyframes3 keyframes3() const { return keyframes<3>([](const Node& n) { return n.vec3(); }); }
    Keyframes1 keyframes1(double scale) const {
        return keyframes<1>([scale](const Node& n) { return Eigen::Matrix<double, 1, 1>(scale * n.number()); });
    }
};

GeneratedMesh parse_generated(const Node& n) {
    n.expect_object({"generate", "radius", "cells", "size"});
    GeneratedMesh g;
    g.kind = n.child("generate").choice({"ball", "bar"});
    if (g.kind == "ball") {
        if (n.has("size")) n.child("size").fail("not a parameter of a generated ball (use radius, cells)");
        if (n.has("radius")) g.radius = n.child("radius").positive();
        if (n.has("cells")) g.cells = n.child("cells").integer(1, 64);
    } else {
        if (n.has("radius")) n.child("radius").fail("not a parameter of a generated bar (use size, cells)");
        if (n.has("size")) {
            g.size = n.child("size").vec3();
            if (!(g.size.minCoeff() > 0.0)) n.child("size").fail("extents must be > 0");
        }
        if (n.has("cells")) {
            const Node c = n.child("cells");
            if (!c.j.is_array() || c.j.size() != 3) c.fail("expected an array of 3 integers");
            for (int k = 0; k < 3; ++k) g.bar_cells[k] = c.item(k).integer(1, 256);
        }
    }
    return g;
}

std::string find_mesh_file(const std::string& name, const std::string& base_dir) {
    const fs::path p(name);
    std::vector<fs::path> candidates;
    if (p.is_absolute()) {
        candidates.push_back(p);
    } else {
        candidates.push_back(fs::path(base_dir) / p);
        candidates.push_back(fs::path(base_dir).parent_path() / p);
        candidates.push_back(fs::current_path() / p);
    }
    for (const fs::path& c : candidates) {
        std::error_code ec;
        if (fs::is_regular_file(c, ec) || fs::is_regular_file(c.string() + ".node", ec) || fs::is_regular_file(c.string() + ".ele", ec))
            return c.lexically_normal().string();
    }
    return {};
}

MeshSpec parse_mesh(const Node& n, const std::string& base_dir) {
    MeshSpec m;
    if (n.j.is_string()) {
        m.file = find_mesh_file(n.string(), base_dir);
        if (m.file.empty()) n.fail("mesh file '" + n.string() + "' not found (looked next to the scene, in its parent directory and in the working directory)");
        return m;
    }
    n.expect_object({"file", "fallback", "generate", "radius", "cells", "size", "scale", "translate", "improve"});
    if (n.has("file") && n.has("generate")) n.fail("give either file or generate, not both");
    if (n.has("file")) {
        // One path or a list of alternatives, the first one found wins.
        const Node f = n.child("file");
        std::vector<std::string> names;
        if (f.j.is_array()) {
            for (std::size_t i = 0; i < f.array(1); ++i) names.push_back(f.item(i).string());
        } else {
            names.push_back(f.string());
        }
        for (const std::string& name : names)
            if (m.file.empty()) m.file = find_mesh_file(name, base_dir);
        if (m.file.empty()) {
            if (!n.has("fallback")) f.fail("mesh file '" + names.front() + "' not found (looked next to the scene, in its parent directory and in the working directory; add a \"fallback\" generated mesh)");
            m.generate = parse_generated(n.child("fallback"));
        }
    } else if (n.has("generate")) {
        json g = json::object();
        for (const char* k : {"generate", "radius", "cells", "size"})
            if (n.has(k)) g[k] = n.j.at(k);
        m.generate = parse_generated(Node{g, n.path, n.file});
    } else {
        n.fail("needs \"file\" or \"generate\"");
    }
    if (n.has("scale")) m.scale = n.child("scale").positive();
    if (n.has("translate")) m.translate = n.child("translate").vec3();
    if (n.has("improve")) {
        const Node im = n.child("improve");
        if (im.j.is_boolean()) {
            m.improve = im.j.get<bool>();
        } else {
            im.expect_object({"min_dihedral", "max_dihedral", "time_limit"});
            m.improve = true;
            if (im.has("min_dihedral")) m.improve_min_dihedral = im.child("min_dihedral").non_negative();
            if (im.has("max_dihedral")) m.improve_max_dihedral = im.child("max_dihedral").positive();
            if (im.has("time_limit")) m.improve_time_limit = im.child("time_limit").positive();
            // The library's own check, so the scene accepts what improve_mesh accepts.
            remesh::ImproveOptions io;
            io.min_angle_goal = m.improve_min_dihedral;
            io.max_angle_goal = m.improve_max_dihedral;
            try {
                remesh::validate_improve_options(io);
            } catch (const remesh::OptionError& e) {
                im.fail(e.what());
            }
        }
    }
    return m;
}

Material parse_material(const Node& n) {
    n.expect_object({"model", "youngs_modulus", "poisson_ratio", "density", "barrier_J", "barrier_stiffness"});
    Material m;
    if (n.has("model"))
        m.model = n.child("model").choice({"stable_neo_hookean", "corotational"}) == "corotational" ? MaterialModel::corotational
                                                                                                    : MaterialModel::stable_neo_hookean;
    if (n.has("youngs_modulus")) m.youngs_modulus = n.child("youngs_modulus").positive();
    if (n.has("poisson_ratio")) {
        m.poisson_ratio = n.child("poisson_ratio").number();
        if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5)) n.child("poisson_ratio").fail("must be in [0, 0.5), got " + n.j.at("poisson_ratio").dump());
    }
    if (n.has("density")) m.density = n.child("density").positive();
    if (n.has("barrier_J")) {
        m.barrier_J = n.child("barrier_J").non_negative();
        if (!(m.barrier_J < 1.0)) n.child("barrier_J").fail("must be in [0, 1)");
    }
    if (n.has("barrier_stiffness")) m.barrier_stiffness = n.child("barrier_stiffness").positive();
    return m;
}

Plane parse_plane(const Node& n, std::size_t index) {
    n.expect_object({"name", "point", "normal", "motion", "stiffness", "active"});
    Plane p;
    p.name = n.has("name") ? n.child("name").string() : "plane" + std::to_string(index);
    if (!n.has("normal")) n.fail("missing key \"normal\"");
    p.normal = n.child("normal").unit_vec3();
    if (n.has("point") && n.has("motion")) n.fail("give either point or motion, not both");
    if (n.has("point"))
        p.point = Keyframes3::constant(n.child("point").vec3());
    else if (n.has("motion"))
        p.point = n.child("motion").keyframes3();
    else
        n.fail("missing key \"point\" (or \"motion\")");
    if (n.has("stiffness")) p.stiffness = n.child("stiffness").positive();
    if (n.has("active")) {
        const Node a = n.child("active");
        if (!a.j.is_array() || a.j.size() != 2) a.fail("expected [from, until] in seconds");
        p.active_from = a.item(0).number();
        p.active_until = a.item(1).number();
        if (!(p.active_until > p.active_from)) a.fail("until must be after from");
    }
    return p;
}

PrescribedSpec parse_prescribed(const Node& n, std::size_t index) {
    n.expect_object({"name", "select", "translate", "rotate", "release"});
    PrescribedSpec p;
    p.name = n.has("name") ? n.child("name").string() : "prescribed" + std::to_string(index);
    if (!n.has("select")) n.fail("missing key \"select\"");
    const Node s = n.child("select");
    s.expect_object({"ids", "box", "nearest"});
    if (s.j.size() != 1) s.fail("give exactly one of ids, box, nearest");
    if (s.has("ids")) {
        const Node ids = s.child("ids");
        const std::size_t k = ids.array(1);
        for (std::size_t i = 0; i < k; ++i) p.select.ids.push_back(ids.item(i).integer(0, 1 << 30));
    } else if (s.has("box")) {
        const Node b = s.child("box");
        b.expect_object({"min", "max"});
        if (!b.has("min") || !b.has("max")) b.fail("needs min and max");
        const Vec3 lo = b.child("min").vec3(), hi = b.child("max").vec3();
        if (!(hi.array() >= lo.array()).all()) b.fail("max must be >= min in every coordinate");
        p.select.box = std::array<Vec3, 2>{lo, hi};
    } else {
        p.select.nearest = s.child("nearest").vec3();
    }
    if (n.has("translate")) p.motion.translation = n.child("translate").keyframes3();
    if (n.has("rotate")) {
        const Node r = n.child("rotate");
        r.expect_object({"center", "axis", "angle_deg"});
        for (const char* k : {"center", "axis", "angle_deg"})
            if (!r.has(k)) r.fail(std::string("missing key \"") + k + "\"");
        p.motion.center = r.child("center").vec3();
        p.motion.axis = r.child("axis").unit_vec3();
        p.motion.angle = r.child("angle_deg").keyframes1(kPi / 180.0);
    }
    if (n.has("release")) p.release_time = n.child("release").non_negative();
    return p;
}

SolverOptions parse_solver(const Node& n) {
    n.expect_object({"newton_tolerance", "max_newton_iterations", "linear_solver", "direct_max_dofs", "cg_tolerance",
                     "max_substep_depth", "project_hessian"});
    SolverOptions s;
    if (n.has("newton_tolerance")) s.newton_tolerance = n.child("newton_tolerance").positive();
    if (n.has("max_newton_iterations")) s.max_newton_iterations = n.child("max_newton_iterations").integer(1, 10000);
    if (n.has("linear_solver")) {
        const std::string k = n.child("linear_solver").choice({"auto", "direct", "cg"});
        s.linear_solver = k == "direct" ? LinearSolverKind::direct : k == "cg" ? LinearSolverKind::cg : LinearSolverKind::automatic;
    }
    if (n.has("direct_max_dofs")) s.direct_max_dofs = n.child("direct_max_dofs").integer(0, 1 << 30);
    if (n.has("cg_tolerance")) s.cg_tolerance = n.child("cg_tolerance").positive();
    if (n.has("max_substep_depth")) s.max_substep_depth = n.child("max_substep_depth").integer(0, 12);
    if (n.has("project_hessian")) s.project_hessian = n.child("project_hessian").boolean();
    return s;
}

}  // namespace

long Scene::steps() const { return std::max<long>(1, std::lround(duration / options.dt)); }

Scene parse_scene(const std::string& text, const std::string& file_name, const std::string& base_dir) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::exception& e) {
        // Not only parse_error: a number beyond double's range ("1e999")
        // is an out_of_range exception of the parser.
        throw SceneError(file_name, "", std::string("invalid JSON: ") + e.what());
    }
    const Node n{root, "", file_name};
    n.expect_object({"name", "description", "mesh", "material", "damping", "gravity", "time", "solver", "planes", "prescribed",
                     "remesh", "output"});
    Scene s;
    s.file = file_name;
    s.name = n.has("name") ? n.child("name").string() : fs::path(file_name).stem().string();
    if (n.has("description")) n.child("description").string();
    if (!n.has("mesh")) n.fail("missing key \"mesh\"");
    s.mesh = parse_mesh(n.child("mesh"), base_dir);
    if (n.has("material")) s.options.material = parse_material(n.child("material"));
    if (n.has("damping")) {
        const Node d = n.child("damping");
        d.expect_object({"mass", "stiffness"});
        if (d.has("mass")) s.options.damping_mass = d.child("mass").non_negative();
        if (d.has("stiffness")) s.options.damping_stiffness = d.child("stiffness").non_negative();
    }
    if (n.has("gravity")) s.options.gravity = n.child("gravity").vec3();
    if (!n.has("time")) n.fail("missing key \"time\"");
    {
        const Node t = n.child("time");
        t.expect_object({"dt", "duration"});
        if (!t.has("dt")) t.fail("missing key \"dt\"");
        if (!t.has("duration")) t.fail("missing key \"duration\"");
        s.options.dt = t.child("dt").positive();
        s.duration = t.child("duration").positive();
    }
    if (n.has("solver")) s.options.solver = parse_solver(n.child("solver"));
    if (n.has("planes")) {
        const Node p = n.child("planes");
        for (std::size_t i = 0; i < p.array(); ++i) s.options.planes.push_back(parse_plane(p.item(i), i));
    }
    if (n.has("prescribed")) {
        const Node p = n.child("prescribed");
        for (std::size_t i = 0; i < p.array(); ++i) s.prescribed.push_back(parse_prescribed(p.item(i), i));
    }
    if (n.has("remesh")) {
        const Node r = n.child("remesh");
        r.expect_object({"mode", "min_dihedral", "max_dihedral", "boundary", "smoothing", "boundary_insertion", "transfer"});
        if (r.has("mode")) s.remesh.mode = r.child("mode").choice({"none", "static", "dynamic"});
        if (r.has("boundary")) s.remesh.boundary = r.child("boundary").choice({"quadric", "constrained", "fixed"});
        if (r.has("smoothing")) s.remesh.smoothing = r.child("smoothing").boolean();
        if (r.has("boundary_insertion")) s.remesh.boundary_insertion = r.child("boundary_insertion").boolean();
        if (r.has("transfer"))
            s.options.rest_transfer = r.child("transfer").choice({"rest_positions", "rest_metric"}) == "rest_metric"
                                          ? RestTransfer::rest_metric
                                          : RestTransfer::rest_positions;
        if (r.has("min_dihedral")) s.remesh.min_dihedral = r.child("min_dihedral").non_negative();
        if (r.has("max_dihedral")) s.remesh.max_dihedral = r.child("max_dihedral").positive();
        // The library's own check, so the scene accepts what the mesher accepts.
        remesh::DynamicOptions dyn;
        dyn.min_dihedral = s.remesh.min_dihedral;
        dyn.max_dihedral = s.remesh.max_dihedral;
        try {
            remesh::validate_dynamic_options(dyn);
        } catch (const remesh::OptionError& e) {
            r.fail(e.what());
        }
    }
    if (n.has("output")) {
        const Node o = n.child("output");
        o.expect_object({"every", "vtu"});
        if (o.has("every")) s.output.every = o.child("every").integer(1, 1 << 30);
        if (o.has("vtu")) s.output.vtu = o.child("vtu").boolean();
    }
    return s;
}

Scene load_scene(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw SceneError(path, "", "cannot open the scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    const fs::path dir = fs::absolute(fs::path(path)).parent_path();
    return parse_scene(ss.str(), path, dir.string());
}

remesh::MeshData build_scene_mesh(const Scene& scene) {
    remesh::MeshData d;
    if (!scene.mesh.file.empty()) {
        try {
            d = remesh::read_mesh(scene.mesh.file);
        } catch (const remesh::Error& e) {
            throw SceneError(scene.file, "mesh", e.what());
        }
    } else {
        const GeneratedMesh& g = *scene.mesh.generate;
        d = g.kind == "ball" ? generate_ball(g.radius, g.cells) : generate_bar(g.size, g.bar_cells);
    }
    for (Vec3& p : d.points) p = scene.mesh.scale * p + scene.mesh.translate;
    if (scene.mesh.improve) {
        // Start from a well-shaped body, as the reference's experiments do
        // (§9.4): the static schedule until the goal holds (or the time limit).
        try {
            remesh::TetMesh tm = remesh::TetMesh::from_data(d);
            remesh::ImproveOptions io;
            io.min_angle_goal = scene.mesh.improve_min_dihedral;
            io.max_angle_goal = scene.mesh.improve_max_dihedral;
            io.time_limit = scene.mesh.improve_time_limit;
            io.advanced.smooth_past_goal = true;  // the body deforms: keep a margin beyond the goal
            remesh::improve_mesh(tm, io);
            d = tm.to_data();
        } catch (const remesh::Error& e) {
            throw SceneError(scene.file, "mesh.improve", e.what());
        }
    }
    return d;
}

SimulationOptions resolve_prescribed(const Scene& scene, const remesh::MeshData& mesh) {
    SimulationOptions o = scene.options;
    o.prescribed.clear();
    const int n = static_cast<int>(mesh.points.size());
    // Boundary vertices, for "nearest".
    std::vector<std::uint8_t> on_boundary(n, 0);
    {
        const remesh::TetMesh tm = remesh::TetMesh::from_data(mesh);
        for (int t = 0; t < tm.tet_capacity(); ++t)
            for (int f = 0; f < 4; ++f)
                if (tm.tet_alive(t) && tm.is_boundary_face(t, f))
                    for (int v : tm.face_vertices(t, f)) on_boundary[v] = 1;
    }
    for (std::size_t g = 0; g < scene.prescribed.size(); ++g) {
        const PrescribedSpec& spec = scene.prescribed[g];
        const std::string key = "prescribed[" + std::to_string(g) + "].select";
        PrescribedGroup grp;
        grp.name = spec.name;
        grp.motion = spec.motion;
        grp.release_time = spec.release_time;
        if (!spec.select.ids.empty()) {
            for (int i : spec.select.ids) {
                if (i >= n) throw SceneError(scene.file, key + ".ids", "vertex " + std::to_string(i) + " out of range (mesh has " + std::to_string(n) + ")");
                grp.vertices.push_back(i);
            }
        } else if (spec.select.box) {
            const auto& b = *spec.select.box;
            for (int i = 0; i < n; ++i)
                if ((mesh.points[i].array() >= b[0].array()).all() && (mesh.points[i].array() <= b[1].array()).all()) grp.vertices.push_back(i);
            if (grp.vertices.empty()) throw SceneError(scene.file, key + ".box", "selects no vertex");
        } else if (spec.select.nearest) {
            int best = -1;
            double best_d = std::numeric_limits<double>::infinity();
            for (int i = 0; i < n; ++i) {
                const double dist = (mesh.points[i] - *spec.select.nearest).squaredNorm();
                if (on_boundary[i] && dist < best_d) {
                    best_d = dist;
                    best = i;
                }
            }
            if (best < 0) throw SceneError(scene.file, key + ".nearest", "the mesh has no boundary vertex");
            grp.vertices.push_back(best);
        }
        std::sort(grp.vertices.begin(), grp.vertices.end());
        grp.vertices.erase(std::unique(grp.vertices.begin(), grp.vertices.end()), grp.vertices.end());
        o.prescribed.push_back(std::move(grp));
    }
    return o;
}

remesh::MeshData generate_bar(const Vec3& size, const std::array<int, 3>& cells) {
    return remesh::box_mesh(cells, Vec3::Zero(), size);
}

remesh::MeshData generate_ball(double radius, int cells) {
    const int n = 2 * cells;
    // The radial map of the grid keeps every tet non-degenerate
    // (kuhn_grid_mesh orients each exactly and throws on a flat one).
    return remesh::kuhn_grid_mesh({n, n, n}, [&](int i, int j, int k) {
        const Vec3 p(-1.0 + 2.0 * i / n, -1.0 + 2.0 * j / n, -1.0 + 2.0 * k / n);
        const double r2 = p.norm();
        return r2 > 0.0 ? Vec3(radius * p * p.lpNorm<Eigen::Infinity>() / r2) : Vec3::Zero();
    });
}

}  // namespace elastic_sim

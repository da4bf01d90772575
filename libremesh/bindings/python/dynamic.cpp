// remesh.DynamicMesher: the step API. A step hands its arrays to NumPy
// without copies (the StepResult's vectors are moved into the arrays) and
// the transfer maps as CSR triplets that the Python layer wraps in
// scipy.sparse.csr_matrix. The GIL is released while the mesher works.
#include "bindings.hpp"

#include <remesh/dynamic.hpp>

#include <mutex>

namespace remesh::python {

namespace {

DynamicOptions read_dynamic_options(Keywords& k, const MeshData& data, const std::shared_ptr<CallbackErrors>& errors) {
    DynamicOptions o;
    k.get("min_angle", o.min_dihedral);
    k.get("max_angle", o.max_dihedral);
    k.get("min_quality", o.min_quality);
    read_quality(k, o.quality);
    read_boundary(k, o.boundary);
    read_operations(k, o.operations);
    read_parallel(k, o.parallel);
    std::string schedule;
    if (k.get("schedule", schedule))
        o.schedule = with_keyword("schedule", [&] { return parse_dynamic_schedule(schedule); });
    k.get("max_substeps", o.max_substeps);
    k.get("transfer_maps", o.transfer_maps);
    k.get("check", o.check_each_step);
    k.get("keep_fixed_tets", o.keep_fixed_tets);
    DynamicTuning& a = o.advanced;
    k.get("max_rounds", a.max_rounds);
    k.get("topological_mean_gain", a.topological_mean_gain);
    k.get("min_volume_length", a.min_volume_length);
    k.get("substep_margin", a.substep_margin);
    k.get("max_tet_growth", a.max_tet_growth);
    k.get("max_step_work", a.max_step_work);
    o.quality.tensor = read_tensor(k, data, errors);
    // Size specs ("2x", ramps over the extent) are read off the mesh.
    if (k.has("size") || k.has("size_field") || k.has("size_ramp") || k.has("size_point")) {
        const TetMesh mesh = [&] {
            py::gil_scoped_release release;
            return TetMesh::from_data(data, nullptr, o.parallel.threads);
        }();
        read_sizes(k, o.sizes, mesh, data, errors);
    } else {
        read_sizes(k, o.sizes, TetMesh{}, data, errors);
    }
    return o;
}

py::tuple csr(std::vector<std::int32_t>&& offsets, std::vector<std::int32_t>&& sources, std::vector<double>&& weights,
              int rows, int columns) {
    if (offsets.empty()) return py::tuple();  // maps not computed (transfer_maps=False)
    return py::make_tuple(vector_array(std::move(weights)), vector_array(std::move(sources)),
                          vector_array(std::move(offsets)), py::make_tuple(rows, columns));
}

py::dict stats_dict(const StepStats& s) {
    py::dict d;
    d["step"] = s.step;
    d["bad_tets_before"] = s.bad_tets_before;
    d["bad_tets_after"] = s.bad_tets_after;
    d["inverted_before"] = s.inverted_before;
    d["inverted_after"] = s.inverted_after;
    d["tets_changed"] = s.tets_changed;
    d["tets"] = s.tets;
    d["vertices"] = s.vertices;
    d["min_dihedral"] = s.min_dihedral;
    d["max_dihedral"] = s.max_dihedral;
    d["remeshed_volume"] = s.remeshed_volume;
    d["remeshed_volume_topological"] = s.remeshed_volume_topological;
    d["cumulative_remeshed_volume"] = s.cumulative_remeshed_volume;
    d["cumulative_remeshed_volume_topological"] = s.cumulative_remeshed_volume_topological;
    d["domain_volume"] = s.domain_volume;
    d["seconds"] = s.seconds;
    d["operations"] = s.operations;
    d["substeps"] = s.substeps;
    d["repair_work"] = s.repair_work;
    py::dict times;
    times["motion"] = s.times.motion;
    times["scan"] = s.times.scan;
    times["boundary"] = s.times.boundary;
    times["repair"] = s.times.repair;
    times["output"] = s.times.output;
    d["times"] = times;
    if (s.surface.active) {
        py::dict surface;
        surface["bound"] = s.surface.bound;
        surface["output_to_input"] = s.surface.output_to_input;
        surface["input_to_output"] = s.surface.input_to_output;
        surface["hausdorff"] = s.surface.hausdorff();
        surface["volume_change"] = s.surface.volume_change();
        surface["feature_edges"] = s.surface.feature_edges;
        surface["bound_relaxed_tets"] = s.bound_relaxed_tets;
        d["surface"] = surface;
    }
    return d;
}

py::dict result_dict(StepResult&& r) {
    py::dict d;
    const int tets = static_cast<int>(r.mesh.tets.size()), vertices = static_cast<int>(r.mesh.points.size());
    TransferMaps& t = r.transfer;
    d["status"] = step_status_name(r.status);
    d["points"] = points_array(std::move(r.mesh.points));
    d["tets"] = tets_array(std::move(r.mesh.tets));
    d["fixed"] = vector_array(std::move(r.fixed)).attr("astype")("bool");
    d["changed_tets"] = vector_array(std::move(r.changed_tets)).attr("astype")("bool");
    d["tet_map"] = csr(std::move(t.tet_offsets), std::move(t.tet_sources), std::move(t.tet_weights), tets, t.old_tets);
    d["vertex_map"] = csr(std::move(t.vertex_offsets), std::move(t.vertex_sources), std::move(t.vertex_weights),
                          vertices, t.old_vertices);
    d["vertex_old_tet"] = t.vertex_old_tet.empty() ? py::object(py::none()) : py::object(vector_array(std::move(t.vertex_old_tet)));
    d["identity"] = t.identity;
    d["stats"] = stats_dict(r.stats);
    return d;
}

std::vector<std::uint8_t> to_mask(const py::object& o, std::size_t n, const char* name) {
    auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(o);
    if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
        throw py::value_error(std::string(name) + ": need one flag per vertex (" + std::to_string(n) + ")");
    std::vector<std::uint8_t> m(a.data(), a.data() + n);
    for (auto& f : m) f = f != 0;
    return m;
}

/// The mesher, its callbacks' error slot, and a lock: the C++ mesher is not
/// thread-safe and runs without the GIL, so two Python threads calling one
/// mesher take turns instead of racing.
class PyDynamicMesher {
public:
    PyDynamicMesher(const Points& points, const Indices& tets, const py::object& fixed, py::dict options,
                    const py::object& logger, const std::string& log_level)
        : m_errors(std::make_shared<CallbackErrors>()) {
        MeshData data = to_mesh_data(points, tets);
        Keywords k(std::move(options));
        DynamicOptions o = read_dynamic_options(k, data, m_errors);
        k.finish();
        Logger log = make_logger(logger, log_level, m_errors);
        std::vector<std::uint8_t> mask;
        if (!fixed.is_none()) mask = to_mask(fixed, data.points.size(), "fixed");
        {
            py::gil_scoped_release release;
            m_mesher = std::make_unique<DynamicMesher>(data, std::move(o), std::move(log));
            if (!mask.empty()) m_mesher->set_fixed(mask);
        }
        m_errors->rethrow();
    }

    template <class F>
    py::dict run(F&& f) {
        StepResult r;
        {
            py::gil_scoped_release release;
            std::lock_guard<std::mutex> lock(m_busy);
            r = f(*m_mesher);
        }
        m_errors->rethrow();
        return result_dict(std::move(r));
    }

    py::dict step(const Points& positions) {
        std::vector<Vec3> p = to_points(positions, "positions");
        return run([&](DynamicMesher& m) { return m.step(p); });
    }
    py::dict step_displacements(const Points& d) {
        std::vector<Vec3> p = to_points(d, "displacements");
        return run([&](DynamicMesher& m) { return m.step_displacements(p); });
    }
    py::dict improve() {
        return run([](DynamicMesher& m) { return m.improve(); });
    }

    void set_fixed_vertex(int vertex, bool fixed) {
        std::lock_guard<std::mutex> lock(m_busy);
        const int n = static_cast<int>(m_mesher->mesh().points.size());
        if (vertex < 0 || vertex >= n)
            throw py::index_error("vertex: " + std::to_string(vertex) + " is not in [0, " + std::to_string(n) + ")");
        m_mesher->set_fixed(vertex, fixed);
    }
    void set_fixed_mask(const py::object& mask) {
        std::lock_guard<std::mutex> lock(m_busy);
        m_mesher->set_fixed(to_mask(mask, m_mesher->mesh().points.size(), "fixed"));
    }

    // Copies: the mesher's own arrays change with every step.
    py::array points() {
        std::lock_guard<std::mutex> lock(m_busy);
        return points_array(std::vector<Vec3>(m_mesher->mesh().points));
    }
    py::array tets() {
        std::lock_guard<std::mutex> lock(m_busy);
        return tets_array(std::vector<TetVertices>(m_mesher->mesh().tets));
    }
    py::object fixed() {
        std::lock_guard<std::mutex> lock(m_busy);
        return vector_array(std::vector<std::uint8_t>(m_mesher->fixed())).attr("astype")("bool");
    }
    double cumulative(bool including_smoothing) {
        std::lock_guard<std::mutex> lock(m_busy);
        return m_mesher->cumulative_remeshed_volume(including_smoothing);
    }

private:
    std::shared_ptr<CallbackErrors> m_errors;
    std::unique_ptr<DynamicMesher> m_mesher;
    std::mutex m_busy;
};

}  // namespace

void bind_dynamic(py::module_& m) {
    py::class_<PyDynamicMesher>(m, "DynamicMesher")
        .def(py::init<const Points&, const Indices&, const py::object&, py::dict, const py::object&, const std::string&>(),
             py::arg("points"), py::arg("tets"), py::arg("fixed"), py::arg("options"), py::arg("logger") = py::none(),
             py::arg("log_level") = "info")
        .def("step", &PyDynamicMesher::step, py::arg("positions"))
        .def("step_displacements", &PyDynamicMesher::step_displacements, py::arg("displacements"))
        .def("improve", &PyDynamicMesher::improve)
        .def("set_fixed_vertex", &PyDynamicMesher::set_fixed_vertex, py::arg("vertex"), py::arg("fixed"))
        .def("set_fixed_mask", &PyDynamicMesher::set_fixed_mask, py::arg("fixed"))
        .def_property_readonly("points", &PyDynamicMesher::points)
        .def_property_readonly("tets", &PyDynamicMesher::tets)
        .def_property_readonly("fixed", &PyDynamicMesher::fixed)
        .def("cumulative_remeshed_volume", &PyDynamicMesher::cumulative, py::arg("including_smoothing") = true);
}

}  // namespace remesh::python

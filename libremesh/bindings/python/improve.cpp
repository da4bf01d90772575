// remesh.improve: improve_mesh on arrays; every `remesh improve` option is a
// keyword (options.cpp for the shared ones).
#include "bindings.hpp"

#include <remesh/improve.hpp>

#include <algorithm>

namespace remesh::python {

namespace {

ImproveOptions read_improve_options(Keywords& k, const TetMesh& mesh, const MeshData& data,
                                    const std::shared_ptr<CallbackErrors>& errors) {
    ImproveOptions o;
    read_quality(k, o.quality);
    read_boundary(k, o.boundary);
    read_operations(k, o.operations);
    read_parallel(k, o.parallel);
    read_sizes(k, o.sizes, mesh, data, errors);
    o.quality.tensor = read_tensor(k, data, errors);
    k.get("min_angle", o.min_angle_goal);
    k.get("max_angle", o.max_angle_goal);
    k.get("time_limit", o.time_limit);
    k.get("seed", o.seed);
    k.get("check", o.check_each_pass);
    ImproveTuning& a = o.advanced;
    k.get("min_relative_gain", a.min_relative_gain);
    k.get("resize_escape", a.resize_escape);
    k.get("goal_focus", a.goal_focus);
    k.get("smooth_past_goal", a.smooth_past_goal);
    k.get("size_phase", a.size_control_phase);
    k.get("size_relax", a.size_relaxation);
    k.get("tensor_sizes", a.tensor_size_control);
    k.get("tensor_stages", a.tensor_stages);
    k.get("max_rounds", a.max_rounds);
    k.get("max_failed_rounds", a.max_failed_rounds);
    k.get("worst_fraction", a.worst_fraction);
    return o;
}

}  // namespace

void bind_improve(py::module_& m) {
    m.def(
        "improve",
        [](const Points& points, const Indices& tets, py::dict options, const py::object& progress,
           const py::object& logger, const std::string& log_level) {
            MeshData data = to_mesh_data(points, tets);
            auto errors = std::make_shared<CallbackErrors>();
            // The mesh is built before the options are read (size specs need it).
            const int threads = options.contains("threads") && !options["threads"].is_none()
                                    ? std::max(0, options["threads"].cast<int>())
                                    : 0;
            Keywords k(std::move(options));
            TetMesh mesh = [&] {
                py::gil_scoped_release release;
                return TetMesh::from_data(data, nullptr, threads);
            }();
            ImproveOptions o = read_improve_options(k, mesh, data, errors);
            k.finish();
            const Logger log = make_logger(logger, log_level, errors);
            const ProgressCallback report = make_progress(progress, errors);
            ImproveResult r;
            {
                py::gil_scoped_release release;
                r = improve_mesh(mesh, o, log, report);
                data = mesh.to_data();
            }
            errors->rethrow();
            return py::make_tuple(points_array(std::move(data.points)), tets_array(std::move(data.tets)),
                                  improve_result_to_json(r));
        },
        py::arg("points"), py::arg("tets"), py::arg("options"), py::arg("progress") = py::none(),
        py::arg("logger") = py::none(), py::arg("log_level") = "info");
}

}  // namespace remesh::python

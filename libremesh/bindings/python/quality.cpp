// remesh.quality: the summary of `remesh quality --json`, as its JSON text
// (the Python layer parses it, so that the keys are the CLI's by construction).
#include "bindings.hpp"

#include <remesh/mesh_quality.hpp>

namespace remesh::python {

void bind_quality(py::module_& m) {
    m.def(
        "quality",
        [](const Points& points, const Indices& tets, py::dict options) {
            const MeshData data = to_mesh_data(points, tets);
            auto errors = std::make_shared<CallbackErrors>();
            Keywords k(std::move(options));
            QualityOptions q;
            read_quality(k, q);
            int threads = 0;
            k.get("threads", threads);
            q.tensor = read_tensor(k, data, errors);
            k.finish();
            std::string json;
            {
                py::gil_scoped_release release;
                const TetMesh mesh = TetMesh::from_data(data, nullptr, threads);
                json = summary_to_json(summarize_quality(mesh, q, threads), q);
            }
            errors->rethrow();
            return json;
        },
        py::arg("points"), py::arg("tets"), py::arg("options"));
}

}  // namespace remesh::python

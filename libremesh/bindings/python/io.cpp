// remesh.read / remesh.write: every format of mesh_io.hpp.
#include "bindings.hpp"

#include <remesh/mesh_io.hpp>

namespace remesh::python {

namespace {

/// {name: array with one row (or value) per tuple} -> NamedArrays.
std::vector<NamedArray> named_arrays(const py::object& arrays, const char* what) {
    std::vector<NamedArray> out;
    if (arrays.is_none()) return out;
    for (auto item : py::cast<py::dict>(arrays)) {
        const std::string name = py::str(item.first);
        auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(item.second);
        if (!a || a.ndim() < 1 || a.ndim() > 2)
            throw py::value_error(std::string(what) + "['" + name + "']: need a 1-D or 2-D numeric array");
        NamedArray n{name, a.ndim() == 2 ? static_cast<int>(a.shape(1)) : 1, {}};
        n.values.assign(a.data(), a.data() + a.size());
        out.push_back(std::move(n));
    }
    return out;
}

}  // namespace

void bind_io(py::module_& m) {
    m.def(
        "read",
        [](const std::string& path) {
            MeshData data;
            {
                py::gil_scoped_release release;
                data = read_mesh(path);
            }
            return mesh_dict(std::move(data));
        },
        py::arg("path"));
    m.def(
        "write",
        [](const std::string& path, const Points& points, const Indices& tets, const py::object& tet_labels,
           const py::object& point_markers, const py::object& faces, const py::object& face_markers,
           const py::object& cell_data, const py::object& point_data) {
            MeshData data = to_mesh_data(points, tets, tet_labels, point_markers, faces, face_markers);
            std::vector<NamedArray> cells = named_arrays(cell_data, "cell_data");
            std::vector<NamedArray> pts = named_arrays(point_data, "point_data");
            const bool extra = !cells.empty() || !pts.empty();
            if (extra && mesh_format(path) != MeshFormat::vtu)
                throw OptionError("cell_data and point_data need a .vtu path, got '" + path + "'");
            py::gil_scoped_release release;
            if (extra) write_vtu(path, data, cells, pts);
            else write_mesh(path, data);
        },
        py::arg("path"), py::arg("points"), py::arg("tets"), py::arg("tet_labels") = py::none(),
        py::arg("point_markers") = py::none(), py::arg("faces") = py::none(), py::arg("face_markers") = py::none(),
        py::arg("cell_data") = py::none(), py::arg("point_data") = py::none());
}

}  // namespace remesh::python

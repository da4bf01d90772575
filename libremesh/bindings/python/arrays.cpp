// NumPy arrays <-> the library's MeshData. Inputs are copied once into the
// vectors the C++ API takes; outputs are moved into NumPy arrays that own
// them (no copy).
#include "bindings.hpp"

#include <cstring>

namespace remesh::python {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
static_assert(sizeof(TetVertices) == 4 * sizeof(std::int32_t), "TetVertices must be four packed int32");

namespace {

void check_shape(const py::array& a, const char* name, py::ssize_t columns) {
    if (a.ndim() != 2 || a.shape(1) != columns)
        throw py::value_error(std::string(name) + ": need an array of shape (n, " + std::to_string(columns) + ")");
}

template <class T, class Array>
std::vector<T> copy_rows(const Array& a) {
    std::vector<T> out(static_cast<std::size_t>(a.shape(0)));
    if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), a.data(), out.size() * sizeof(T));
    return out;
}

template <class T>
std::vector<T> optional_vector(const py::object& o, std::size_t n, const char* name) {
    if (o.is_none()) return {};
    auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(o);
    if (!a || a.ndim() != 1 || static_cast<std::size_t>(a.shape(0)) != n)
        throw py::value_error(std::string(name) + ": need a 1-D array of " + std::to_string(n) + " integers");
    return std::vector<T>(a.data(), a.data() + n);
}

}  // namespace

std::vector<Vec3> to_points(const Points& a, const char* name) {
    check_shape(a, name, 3);
    return copy_rows<Vec3>(a);
}

std::vector<TetVertices> to_tets(const Indices& a, const char* name) {
    check_shape(a, name, 4);
    return copy_rows<TetVertices>(a);
}

MeshData to_mesh_data(const Points& points, const Indices& tets, const py::object& tet_labels,
                      const py::object& point_markers, const py::object& faces, const py::object& face_markers) {
    MeshData m;
    m.points = to_points(points, "points");
    m.tets = to_tets(tets, "tets");
    m.tet_labels = optional_vector<int>(tet_labels, m.tets.size(), "tet_labels");
    m.point_markers = optional_vector<int>(point_markers, m.points.size(), "point_markers");
    if (!faces.is_none()) {
        auto f = Indices::ensure(faces);
        if (!f || f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("faces: need an array of shape (k, 3)");
        const std::size_t k = static_cast<std::size_t>(f.shape(0));
        const std::vector<int> markers = face_markers.is_none() ? std::vector<int>(k, 0)
                                                                : optional_vector<int>(face_markers, k, "face_markers");
        m.faces.resize(k);
        for (std::size_t i = 0; i < k; ++i) {
            for (int j = 0; j < 3; ++j) m.faces[i].v[j] = f.at(i, j);
            m.faces[i].marker = markers[i];
        }
    } else if (!face_markers.is_none()) {
        throw py::value_error("face_markers: given without faces");
    }
    return m;
}

py::array points_array(std::vector<Vec3>&& v) {
    auto* owned = new std::vector<Vec3>(std::move(v));
    py::capsule base(owned, [](void* p) { delete static_cast<std::vector<Vec3>*>(p); });
    return py::array_t<double>({static_cast<py::ssize_t>(owned->size()), py::ssize_t{3}},
                               reinterpret_cast<const double*>(owned->data()), base);
}

py::array tets_array(std::vector<TetVertices>&& v) {
    auto* owned = new std::vector<TetVertices>(std::move(v));
    py::capsule base(owned, [](void* p) { delete static_cast<std::vector<TetVertices>*>(p); });
    return py::array_t<std::int32_t>({static_cast<py::ssize_t>(owned->size()), py::ssize_t{4}},
                                     reinterpret_cast<const std::int32_t*>(owned->data()), base);
}

py::dict mesh_dict(MeshData&& m) {
    py::dict d;
    const bool has_faces = !m.faces.empty();
    std::vector<std::int32_t> face_vertices, face_markers;
    for (const MarkedFace& f : m.faces) {
        face_vertices.insert(face_vertices.end(), f.v.begin(), f.v.end());
        face_markers.push_back(f.marker);
    }
    d["points"] = points_array(std::move(m.points));
    d["tets"] = tets_array(std::move(m.tets));
    d["tet_labels"] = m.tet_labels.empty() ? py::object(py::none()) : py::object(vector_array(std::move(m.tet_labels)));
    d["point_markers"] =
        m.point_markers.empty() ? py::object(py::none()) : py::object(vector_array(std::move(m.point_markers)));
    if (has_faces) {
        d["faces"] = vector_array(std::move(face_vertices)).reshape({py::ssize_t(-1), py::ssize_t(3)});
        d["face_markers"] = vector_array(std::move(face_markers));
    } else {
        d["faces"] = py::none();
        d["face_markers"] = py::none();
    }
    return d;
}

}  // namespace remesh::python

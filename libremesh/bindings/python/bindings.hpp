#pragma once
// Shared pieces of the _remesh extension: NumPy <-> MeshData, Python
// callables behind the library's callbacks, and the option vocabulary read
// from the keyword dictionaries that the pure-Python layer (remesh/) passes
// down. Only the library's public headers are used.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <remesh/error.hpp>
#include <remesh/log.hpp>
#include <remesh/mesh_data.hpp>
#include <remesh/options.hpp>
#include <remesh/quality.hpp>
#include <remesh/size_field.hpp>
#include <remesh/tensor_field.hpp>
#include <remesh/tet_mesh.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace remesh::python {

namespace py = pybind11;

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Indices = py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>;

void bind_errors(py::module_& m);
void bind_io(py::module_& m);
void bind_quality(py::module_& m);
void bind_improve(py::module_& m);
void bind_dynamic(py::module_& m);

// ---- arrays (arrays.cpp) ---------------------------------------------------

/// (n, 3) float64 -> Vec3s (the one copy the C++ API needs). `name` names
/// the argument in the ValueError for a wrong shape.
std::vector<Vec3> to_points(const Points& a, const char* name);
/// (m, 4) int32 -> tets.
std::vector<TetVertices> to_tets(const Indices& a, const char* name);
/// points + tets (+ optional labels, markers, faces) as MeshData.
MeshData to_mesh_data(const Points& points, const Indices& tets, const py::object& tet_labels = py::none(),
                      const py::object& point_markers = py::none(), const py::object& faces = py::none(),
                      const py::object& face_markers = py::none());

/// The vector handed to NumPy without a copy: the array owns it.
py::array points_array(std::vector<Vec3>&& v);
py::array tets_array(std::vector<TetVertices>&& v);
template <class T>
py::array_t<T> vector_array(std::vector<T>&& v) {
    auto* owned = new std::vector<T>(std::move(v));
    py::capsule base(owned, [](void* p) { delete static_cast<std::vector<T>*>(p); });
    return py::array_t<T>({static_cast<py::ssize_t>(owned->size())}, owned->data(), base);
}
/// MeshData as the dict remesh.read returns (points, tets, tet_labels,
/// point_markers, faces, face_markers; empty optional parts are None).
py::dict mesh_dict(MeshData&& m);

// ---- callables (callbacks.cpp) ---------------------------------------------

/// The first Python exception raised inside a callback the library called
/// (a callback cannot throw through the library: it records the error and
/// asks the library to stop, and the binding raises it once the call has
/// returned). Accessed with the GIL held only.
class CallbackErrors {
public:
    bool failed() const { return m_error.has_value(); }
    void capture(py::error_already_set&& e) {
        if (!m_error) m_error.emplace(std::move(e));
    }
    /// Raises the recorded exception, if any (GIL held).
    void rethrow() {
        if (m_error) {
            py::error_already_set e = std::move(*m_error);
            m_error.reset();
            throw e;
        }
    }
    ~CallbackErrors();

private:
    std::optional<py::error_already_set> m_error;
};

/// A Python callable that C++ code may copy and call from any thread: the
/// object is reference-counted through a shared_ptr (copies of the
/// std::function never touch Python's reference counts) and every call takes
/// the GIL.
struct PyCallable {
    py::object fn;
    std::shared_ptr<CallbackErrors> errors;
    ~PyCallable();
};

/// A Logger forwarding to `logger(level_name, message)` (None: discard).
Logger make_logger(const py::object& logger, const std::string& level, const std::shared_ptr<CallbackErrors>& errors);
/// A ProgressCallback calling `progress(stage, fraction, status)` (None: no
/// call); it also stops the library on a pending KeyboardInterrupt, and when
/// the callable returns False or raises.
ProgressCallback make_progress(const py::object& progress, const std::shared_ptr<CallbackErrors>& errors);

// ---- options (options.cpp) -------------------------------------------------

/// The keyword dictionary of one call. get() reads a key that is present
/// and not None; finish() rejects keys nobody read (so that a keyword of
/// the Python layer cannot be silently ignored by the extension).
class Keywords {
public:
    explicit Keywords(py::dict d) : m_dict(std::move(d)) {}
    template <class T>
    bool get(const char* key, T& out) {
        py::object v = take(key);
        if (v.is_none()) return false;
        try {
            out = v.cast<T>();
        } catch (const py::cast_error&) {
            throw py::type_error(std::string(key) + ": cannot use a " + std::string(py::str(v.get_type().attr("__name__"))));
        }
        return true;
    }
    py::object take(const char* key);
    /// True if `key` is present and not None (without reading it).
    bool has(const char* key) const { return m_dict.contains(key) && !m_dict[key].is_none(); }
    void finish();

private:
    py::dict m_dict;
    std::vector<std::string> m_read;
};

/// Runs f; an OptionError from the library comes out prefixed with the
/// keyword it came from.
template <class F>
auto with_keyword(const std::string& key, F&& f) {
    try {
        return f();
    } catch (const OptionError& e) {
        throw OptionError(key + ": " + e.what());
    }
}

void read_quality(Keywords& k, QualityOptions& q);
void read_boundary(Keywords& k, BoundaryOptions& b);
void read_operations(Keywords& k, OperationOptions& o);
void read_parallel(Keywords& k, ParallelOptions& p);
/// Size limits: size= (number, spec string, per-vertex array or callable),
/// size_field= (file), size_array=, size_ramp=, size_point=, keep_sizes=,
/// size_range=(s, l). The field needs the mesh.
void read_sizes(Keywords& k, SizeOptions& s, const TetMesh& mesh, const MeshData& data,
                const std::shared_ptr<CallbackErrors>& errors);
/// tensor= (spec string, 3x3 array, (n, 3, 3) per-vertex array or callable).
TensorField read_tensor(Keywords& k, const MeshData& data, const std::shared_ptr<CallbackErrors>& errors);

}  // namespace remesh::python

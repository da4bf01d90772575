// The option vocabulary shared by remesh.improve and remesh.DynamicMesher,
// read from the keywords the Python layer passes down. The names are the
// CLI's flags in snake_case (--no-edge-removal -> edge_removal=False).
#include "bindings.hpp"

#include <remesh/boundary.hpp>
#include <remesh/parallel.hpp>

#include <pybind11/stl.h>  // size_range=(s, l)

#include <algorithm>
#include <cmath>

namespace remesh::python {

py::object Keywords::take(const char* key) {
    m_read.emplace_back(key);
    if (!m_dict.contains(key)) return py::none();
    return m_dict[key];
}

void Keywords::finish() {
    for (auto item : m_dict) {
        const std::string key = py::str(item.first);
        if (std::find(m_read.begin(), m_read.end(), key) == m_read.end())
            throw py::type_error("unexpected keyword argument '" + key + "'");
    }
}

void read_quality(Keywords& k, QualityOptions& q) {
    std::string measure;
    if (k.get("measure", measure)) q.measure = with_keyword("measure", [&] { return parse_measure(measure); });
    k.get("bias", q.obtuse_bias);
}

void read_boundary(Keywords& k, BoundaryOptions& b) {
    std::string mode;
    if (k.get("boundary", mode)) b.mode = with_keyword("boundary", [&] { return parse_boundary_mode(mode); });
    k.get("quadric_offset", b.quadric_offset);
    k.get("quadric_scale", b.quadric_scale);
    k.get("flip_angle", b.flip_angle);
    k.get("hausdorff", b.hausdorff);
    k.get("hausdorff_abs", b.hausdorff_absolute);
    k.get("feature_angle", b.feature_angle);
}

void read_operations(Keywords& k, OperationOptions& o) {
    k.get("smoothing", o.smoothing);
    k.get("edge_removal", o.edge_removal);
    k.get("boundary_edge_removal", o.boundary_edge_removal);
    k.get("face_removal", o.face_removal);
    k.get("multi_face_removal", o.multi_face_removal);
    k.get("flip22", o.flip_22);
    k.get("contraction", o.contraction);
    k.get("insertion", o.insertion);
    k.get("boundary_insertion", o.boundary_insertion);
    // As --no-face-removal: multi-face removal is part of face removal.
    if (!o.face_removal) o.multi_face_removal = false;
}

void read_parallel(Keywords& k, ParallelOptions& p) {
    if (k.get("threads", p.threads) && p.threads < 0)
        throw OptionError("threads: need 0 (all cores) or a positive count, got " + std::to_string(p.threads));
    std::string passes;
    if (k.get("passes", passes)) p.scheduling = with_keyword("passes", [&] { return parse_pass_scheduling(passes); });
    k.get("speculative_min_tets", p.speculative_min_tets);
}

namespace {

bool is_number(const py::object& o) {
    return py::isinstance<py::float_>(o) || (py::isinstance<py::int_>(o) && !py::isinstance<py::bool_>(o));
}

SizeField size_from_value(const py::object& v, const TetMesh& mesh, const MeshData& data,
                          const std::shared_ptr<CallbackErrors>& errors) {
    if (is_number(v)) return SizeField::constant(v.cast<double>());
    if (py::isinstance<py::str>(v)) return parse_size_field(v.cast<std::string>(), mesh);
    if (PyCallable_Check(v.ptr())) {
        auto call = std::make_shared<PyCallable>(PyCallable{v, errors});
        return SizeField::from_function(
            [call](const Vec3& x) {
                py::gil_scoped_acquire gil;
                if (call->errors->failed()) return std::nan("");
                try {
                    py::array_t<double> p(3);
                    std::copy(x.data(), x.data() + 3, p.mutable_data());
                    return call->fn(p).cast<double>();
                } catch (py::error_already_set& e) {
                    call->errors->capture(std::move(e));
                } catch (const py::cast_error&) {
                    PyErr_SetString(PyExc_TypeError, "size: the callable must return a number");
                    call->errors->capture(py::error_already_set());
                }
                return std::nan("");  // not limited here (SizeField::from_function)
            },
            "Python callable");
    }
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
    if (!a || a.ndim() != 1)
        throw py::value_error("size: need a length, a spec string, one value per vertex or a callable");
    return SizeField::from_vertex_values(data, std::vector<double>(a.data(), a.data() + a.shape(0)));
}

}  // namespace

void read_sizes(Keywords& k, SizeOptions& s, const TetMesh& mesh, const MeshData& data,
                const std::shared_ptr<CallbackErrors>& errors) {
    const py::object size = k.take("size");
    std::string size_field, size_array, ramp, point;
    const bool has_file = k.get("size_field", size_field), has_array = k.get("size_array", size_array);
    const bool has_ramp = k.get("size_ramp", ramp), has_point = k.get("size_point", point);
    k.get("keep_sizes", s.keep_input);
    if (!size.is_none() + has_file + has_ramp + has_point > 1)
        throw OptionError("choose one of size, size_field, size_ramp and size_point");
    if (has_array && !has_file) throw OptionError("size_array: needs size_field (a .vtu file)");
    if (!size.is_none()) s.field = with_keyword("size", [&] { return size_from_value(size, mesh, data, errors); });
    if (has_file) s.field = load_size_field(size_field, data, size_array);
    if (has_ramp) s.field = with_keyword("size_ramp", [&] { return parse_size_field("ramp:" + ramp, mesh); });
    if (has_point) s.field = with_keyword("size_point", [&] { return parse_size_field("point:" + point, mesh); });
    std::pair<double, double> range;
    if (k.get("size_range", range)) {
        if (!(range.first > 0 && range.first <= 1 && range.second >= 1 && std::isfinite(range.second)))
            throw OptionError("size_range: need 0 < s <= 1 <= l, got (" + std::to_string(range.first) + ", " +
                              std::to_string(range.second) + ")");
        s.shortest = range.first;
        s.longest = range.second;
    }
}

TensorField read_tensor(Keywords& k, const MeshData& data, const std::shared_ptr<CallbackErrors>& errors) {
    const py::object v = k.take("tensor");
    if (v.is_none()) return {};
    return with_keyword("tensor", [&]() -> TensorField {
        if (py::isinstance<py::str>(v)) return parse_tensor_field(v.cast<std::string>(), data);
        if (PyCallable_Check(v.ptr())) {
            auto call = std::make_shared<PyCallable>(PyCallable{v, errors});
            return TensorField::from_function(
                [call](const Vec3& x) -> Mat3 {
                    py::gil_scoped_acquire gil;
                    if (!call->errors->failed()) {
                        try {
                            py::array_t<double> p(3);
                            std::copy(x.data(), x.data() + 3, p.mutable_data());
                            auto e = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(call->fn(p));
                            if (!e || e.ndim() != 2 || e.shape(0) != 3 || e.shape(1) != 3) {
                                PyErr_SetString(PyExc_ValueError, "tensor: the callable must return a 3x3 array");
                                throw py::error_already_set();
                            }
                            Mat3 E;
                            for (int i = 0; i < 3; ++i)
                                for (int j = 0; j < 3; ++j) E(i, j) = e.at(i, j);
                            return E;
                        } catch (py::error_already_set& e) {
                            call->errors->capture(std::move(e));
                        }
                    }
                    return Mat3::Identity();  // the call fails once it returns (the error is raised)
                },
                "Python callable");
        }
        auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v);
        if (a && a.ndim() == 2 && a.shape(0) == 3 && a.shape(1) == 3) {
            Mat3 E;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) E(i, j) = a.at(i, j);
            return TensorField::constant(E);
        }
        if (a && a.ndim() == 3 && a.shape(1) == 3 && a.shape(2) == 3) {
            std::vector<Mat3> values(static_cast<std::size_t>(a.shape(0)));
            for (std::size_t n = 0; n < values.size(); ++n)
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j) values[n](i, j) = a.at(n, i, j);
            return TensorField::from_vertex_values(data, std::move(values));
        }
        throw py::value_error("tensor: need a spec string, a 3x3 array, an (n, 3, 3) array or a callable");
    });
}

}  // namespace remesh::python

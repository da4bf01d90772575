// The library's exceptions as Python exceptions: remesh.Error and its
// subclasses, which also derive from the built-in exception a Python caller
// would catch for the same problem (ValueError for bad meshes and options,
// OSError for files).
#include "bindings.hpp"

#include <remesh/error.hpp>

namespace remesh::python {

namespace {

PyObject* g_error = nullptr;
PyObject* g_invalid_mesh = nullptr;
PyObject* g_option = nullptr;
PyObject* g_io = nullptr;

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
    const std::string qualified = std::string("remesh.") + name;
    PyObject* e = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
    if (!e) throw py::error_already_set();
    m.add_object(name, py::handle(e));
    return e;
}

void raise_io_error(const IoError& e) {
    py::object exc = py::reinterpret_borrow<py::object>(g_io)(e.what());
    exc.attr("file") = e.file();  // (not OSError.filename: it would rewrite str(e))
    exc.attr("line") = e.line();
    PyErr_SetObject(g_io, exc.ptr());
}

}  // namespace

void bind_errors(py::module_& m) {
    const py::handle exception(PyExc_Exception), value_error(PyExc_ValueError), os_error(PyExc_OSError);
    g_error = new_exception(m, "Error", "Base class of every libremesh error.", py::make_tuple(exception));
    const py::handle error(g_error);
    g_invalid_mesh = new_exception(m, "InvalidMeshError",
                                   "The mesh is not a valid tetrahedral mesh (fold, degenerate tet, non-manifold "
                                   "face, ...); the message names the elements.",
                                   py::make_tuple(error, value_error));
    g_option = new_exception(m, "OptionError", "An option has an impossible value; the message names it.",
                             py::make_tuple(error, value_error));
    g_io = new_exception(m, "IoError",
                         "A file could not be read or written. file and line (0 when no line applies) "
                         "locate the problem.",
                         py::make_tuple(error, os_error));
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const IoError& e) {
            raise_io_error(e);
        } catch (const InvalidMeshError& e) {
            PyErr_SetString(g_invalid_mesh, e.what());
        } catch (const OptionError& e) {
            PyErr_SetString(g_option, e.what());
        } catch (const Error& e) {
            PyErr_SetString(g_error, e.what());
        }
    });
}

}  // namespace remesh::python

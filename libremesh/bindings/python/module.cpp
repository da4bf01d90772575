// The _remesh extension module. The public Python API is the package
// remesh/ (remesh/__init__.py): it checks arrays, names arguments in its
// errors, documents every keyword and wraps the results; this module is the
// thin layer over the library's public headers underneath it.
#include "bindings.hpp"

#include <remesh/parallel.hpp>

PYBIND11_MODULE(_remesh, m) {
    m.doc() = "libremesh's C++ core; use the remesh package.";
    remesh::python::bind_errors(m);
    remesh::python::bind_io(m);
    remesh::python::bind_quality(m);
    remesh::python::bind_improve(m);
    remesh::python::bind_dynamic(m);
    m.def("openmp_enabled", &remesh::openmp_enabled, "True if the library was built with OpenMP.");
}

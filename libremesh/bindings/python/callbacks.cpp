// Python callables behind the library's logger, progress and field
// callbacks. The library runs with the GIL released; each call into Python
// takes it (from whichever thread the library calls on), and a Python
// exception is recorded instead of being thrown through the library.
#include "bindings.hpp"

namespace remesh::python {

CallbackErrors::~CallbackErrors() {
    if (m_error) {
        // A recorded exception that was never raised still owns Python objects.
        py::gil_scoped_acquire gil;
        m_error.reset();
    }
}

PyCallable::~PyCallable() {
    if (fn && Py_IsInitialized()) {
        py::gil_scoped_acquire gil;
        fn = py::object();
    } else {
        fn.release();  // interpreter gone: nothing left to release the reference to
    }
}

namespace {

const char* level_name(LogLevel level) {
    switch (level) {
        case LogLevel::debug: return "debug";
        case LogLevel::info: return "info";
        case LogLevel::warning: return "warning";
        case LogLevel::error: return "error";
    }
    return "info";
}

LogLevel parse_level(const std::string& s) {
    for (LogLevel l : {LogLevel::debug, LogLevel::info, LogLevel::warning, LogLevel::error})
        if (s == level_name(l)) return l;
    throw OptionError("log_level: unknown level '" + s + "' (valid: debug, info, warning, error)");
}

}  // namespace

Logger make_logger(const py::object& logger, const std::string& level, const std::shared_ptr<CallbackErrors>& errors) {
    const LogLevel min_level = parse_level(level);
    if (logger.is_none()) return Logger{};
    if (!PyCallable_Check(logger.ptr())) throw py::type_error("logger: need a callable (level, message) or None");
    auto call = std::make_shared<PyCallable>(PyCallable{logger, errors});
    return Logger(
        [call](LogLevel l, const std::string& message) {
            py::gil_scoped_acquire gil;
            if (call->errors->failed()) return;
            try {
                call->fn(level_name(l), message);
            } catch (py::error_already_set& e) {
                call->errors->capture(std::move(e));
            }
        },
        min_level);
}

ProgressCallback make_progress(const py::object& progress, const std::shared_ptr<CallbackErrors>& errors) {
    if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
        throw py::type_error("progress: need a callable (stage, fraction, status) or None");
    auto call = std::make_shared<PyCallable>(PyCallable{progress, errors});
    return [call](const std::string& stage, double fraction, const std::string& status) {
        py::gil_scoped_acquire gil;
        CallbackErrors& errors = *call->errors;
        if (errors.failed()) return false;
        // Ctrl-C while the library runs: stop it and raise KeyboardInterrupt afterwards.
        if (PyErr_CheckSignals() != 0) {
            errors.capture(py::error_already_set());
            return false;
        }
        if (call->fn.is_none()) return true;
        try {
            py::object r = call->fn(stage, fraction, status);
            return r.is_none() || PyObject_IsTrue(r.ptr()) != 0;
        } catch (py::error_already_set& e) {
            errors.capture(std::move(e));
            return false;
        }
    };
}

}  // namespace remesh::python

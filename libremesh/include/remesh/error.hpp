#pragma once
/// @file error.hpp
/// @brief Exceptions thrown at the libremesh API boundary.

#include <remesh/export.hpp>
#include <stdexcept>
#include <string>

namespace remesh {

/// Base class of all libremesh errors.
class REMESH_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// A file could not be read or written. what() reads "FILE:LINE: message"
/// (LINE omitted when it does not apply).
class REMESH_API IoError : public Error {
public:
    IoError(const std::string& file, long line, const std::string& message)
        : Error(line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message),
          m_file(file), m_line(line) {}
    const std::string& file() const { return m_file; }
    long line() const { return m_line; }

private:
    std::string m_file;
    long m_line;
};

/// The mesh given to the library is not a valid tetrahedral mesh (fold,
/// degenerate tet, non-manifold face, ...). The message names the elements.
class REMESH_API InvalidMeshError : public Error {
public:
    using Error::Error;
};

/// An option has an impossible value.
class REMESH_API OptionError : public Error {
public:
    using Error::Error;
};

}  // namespace remesh

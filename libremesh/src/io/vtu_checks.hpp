#pragma once
/// @file vtu_checks.hpp
/// @brief Private: the checks a .vtu file must pass before VTK's XML reader
/// sees it. VTK 9.1 trusts the sizes a file announces — it allocates arrays
/// from them before reading any data — and crashes on some malformed files,
/// so everything VTK would size an allocation by is bounded here by what the
/// file can hold.

#include <string>

namespace remesh::io {

/// What the checks saw of the file's structure.
struct VtuLayout {
    int pieces = 0;  ///< Piece elements of the UnstructuredGrid
};

/// @throws IoError(path, 0, ...) if the file is truncated, announces more
/// points, cells or connectivity entries than its size allows, has a
/// compression header no compressor could have written, or holds two data
/// arrays of the same name in one section.
VtuLayout check_before_vtk_reads(const std::string& path);

}  // namespace remesh::io

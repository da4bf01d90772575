#pragma once
// Private: one per-vertex point-data array read from a VTU file — the file
// form of the per-vertex size fields (ch. 6) and tensor fields (ch. 7).
#include <string>
#include <vector>

namespace remesh::io {

/// True if @p path ends in ".vtu" (any case).
bool has_vtu_extension(const std::string& path);

/// What a caller accepts, for choosing the array and wording the errors.
struct PointArraySpec {
    std::vector<int> components;             ///< accepted component counts
    std::vector<std::string> default_names;  ///< chosen without being named
    std::string content;                     ///< "sizes", "tensors" (in errors)
    std::string naming_hint;                 ///< e.g. "name it 'size'"
    std::string expected_components;         ///< e.g. "1", "6 (XX YY ZZ XY YZ XZ) or 9"
};

/// A point array: @p components values per vertex, row-major.
struct PointArray {
    std::string name;
    int components = 0;
    std::vector<double> values;
};

/// The point array @p wanted of the VTU file @p path; if @p wanted is empty,
/// the one with a default name, or else the only one with an accepted
/// component count. It must have one tuple per vertex (@p vertices).
/// @throws IoError naming the file and the problem.
PointArray read_vtu_point_array(const std::string& path, const std::string& wanted, std::size_t vertices,
                                const PointArraySpec& spec);

}  // namespace remesh::io

// Format dispatch, write-time checks and load_mesh.
#include <remesh/mesh_io.hpp>

#include "io/formats.hpp"
#include "io/text_input.hpp"

#include <remesh/error.hpp>

#include <cmath>

namespace remesh {

namespace {

/// Lower-case extension including the dot ("" if none).
std::string extension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return {};
    if (dot == (slash == std::string::npos ? 0 : slash + 1)) return {};  // hidden file name, no extension
    std::string ext = path.substr(dot);
    for (char& c : ext)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return ext;
}

bool is_tetgen_extension(const std::string& ext) { return ext == ".node" || ext == ".ele" || ext == ".face"; }

/// The TetGen base name of a path ("a/b.node" -> "a/b", "a/b" -> "a/b").
std::string tetgen_base(const std::string& path) {
    return is_tetgen_extension(extension(path)) ? path.substr(0, path.find_last_of('.')) : path;
}

[[noreturn]] void unknown_extension(const std::string& path, const std::string& ext) {
    throw IoError(path, 0,
                  "unknown mesh file extension '" + ext + "' (expected .node, .ele, .face, .mesh, .vtu or .vtk)");
}

}  // namespace

MeshFormat mesh_format(const std::string& path) {
    const std::string ext = extension(path);
    if (ext.empty() || is_tetgen_extension(ext)) return MeshFormat::tetgen;
    if (ext == ".mesh") return MeshFormat::medit;
    if (ext == ".vtu") return MeshFormat::vtu;
    if (ext == ".vtk") return MeshFormat::vtk_legacy;
    unknown_extension(path, ext);
}

MeshData read_mesh(const std::string& path) {
    const std::string ext = extension(path);
    const bool known = ext.empty() || is_tetgen_extension(ext) || ext == ".mesh" || ext == ".vtu" || ext == ".vtk";
    if (!known) {
        if (io::is_regular_file(path + ".node")) return io::read_tetgen(path);
        unknown_extension(path, ext);
    }
    switch (mesh_format(path)) {
        case MeshFormat::tetgen:
            return io::read_tetgen(tetgen_base(path));
        case MeshFormat::medit:
            return io::read_medit(path);
        case MeshFormat::vtu:
            return io::read_vtu(path);
        case MeshFormat::vtk_legacy:
            return io::read_vtk_legacy(path);
    }
    unknown_extension(path, ext);
}

void write_mesh(const std::string& path, const MeshData& data) {
    switch (mesh_format(path)) {
        case MeshFormat::tetgen:
            return io::write_tetgen(tetgen_base(path), data);
        case MeshFormat::medit:
            return io::write_medit(path, data);
        case MeshFormat::vtu:
            return io::write_vtu_file(path, data, {}, {});
        case MeshFormat::vtk_legacy:
            return io::write_vtk_legacy(path, data);
    }
}

void write_vtu(const std::string& path, const MeshData& data, const std::vector<NamedArray>& cell_data,
               const std::vector<NamedArray>& point_data) {
    io::write_vtu_file(path, data, cell_data, point_data);
}

TetMesh load_mesh(const std::string& path, BuildReport* report, int threads) {
    const MeshData data = read_mesh(path);
    try {
        return TetMesh::from_data(data, report, threads);
    } catch (const InvalidMeshError& e) {
        throw IoError(path, 0, e.what());
    }
}

namespace io {

namespace {

[[noreturn]] void bad_data(const std::string& path, const std::string& message) {
    throw IoError(path, 0, "cannot write: " + message);
}

template <std::size_t N>
void check_refs(const std::string& path, const std::array<VertexId, N>& v, std::size_t nv, const char* what,
                std::size_t index) {
    for (std::size_t a = 0; a < N; ++a) {
        if (v[a] < 0 || static_cast<std::size_t>(v[a]) >= nv) {
            bad_data(path, std::string(what) + " " + std::to_string(index) + " references vertex " +
                               std::to_string(v[a]) + " of " + std::to_string(nv));
        }
        for (std::size_t b = 0; b < a; ++b)
            if (v[a] == v[b])
                bad_data(path, std::string(what) + " " + std::to_string(index) + " has a repeated vertex");
    }
}

}  // namespace

void check_for_write(const std::string& path, const MeshData& data) {
    const std::size_t nv = data.points.size(), nt = data.tets.size();
    if (nv == 0) bad_data(path, "the mesh has no vertices");
    if (nt == 0) bad_data(path, "the mesh has no tetrahedra");
    for (std::size_t i = 0; i < nv; ++i) {
        if (!data.points[i].allFinite()) bad_data(path, "vertex " + std::to_string(i) + " has a non-finite coordinate");
    }
    for (std::size_t i = 0; i < nt; ++i) check_refs(path, data.tets[i], nv, "tetrahedron", i);
    for (std::size_t i = 0; i < data.faces.size(); ++i) check_refs(path, data.faces[i].v, nv, "face", i);
    if (!data.tet_labels.empty() && data.tet_labels.size() != nt) {
        bad_data(path,
                 std::to_string(data.tet_labels.size()) + " tet labels for " + std::to_string(nt) + " tetrahedra");
    }
    if (!data.point_markers.empty() && data.point_markers.size() != nv) {
        bad_data(path,
                 std::to_string(data.point_markers.size()) + " point markers for " + std::to_string(nv) + " vertices");
    }
}

}  // namespace io

}  // namespace remesh

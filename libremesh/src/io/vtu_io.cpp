// VTK XML unstructured grid (.vtu) reading and writing through VTK.
#include "io/formats.hpp"
#include "io/text_input.hpp"
#include "io/text_output.hpp"
#include "io/vtk_cells.hpp"
#include "io/vtk_support.hpp"
#include "io/vtu_checks.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <array>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace remesh::io {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "points are copied as packed xyz triples");

template <class T>
using Ptr = vtkSmartPointer<T>;

/// vtkDoubleArray/vtkIntArray filled from a vector.
template <class Array, class T>
Ptr<Array> make_array(const char* name, int components, const std::vector<T>& values) {
    auto array = Ptr<Array>::New();
    array->SetName(name);
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(static_cast<vtkIdType>(values.size() / static_cast<std::size_t>(components)));
    for (std::size_t i = 0; i < values.size(); ++i) array->SetValue(static_cast<vtkIdType>(i), values[i]);
    return array;
}

Ptr<vtkUnstructuredGrid> make_grid(const MeshData& data) {
    const std::size_t nt = data.tets.size(), nf = data.faces.size();
    auto xyz = Ptr<vtkDoubleArray>::New();
    xyz->SetNumberOfComponents(3);
    xyz->SetNumberOfTuples(static_cast<vtkIdType>(data.points.size()));
    if (!data.points.empty())
        std::memcpy(xyz->GetPointer(0), data.points.data(), 3 * sizeof(double) * data.points.size());
    auto points = Ptr<vtkPoints>::New();
    points->SetData(xyz);

    std::vector<std::int64_t> offsets{0}, connectivity;
    offsets.reserve(nt + nf + 1);
    connectivity.reserve(4 * nt + 3 * nf);
    for (const TetVertices& t : data.tets) {
        connectivity.insert(connectivity.end(), t.begin(), t.end());
        offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    }
    for (const MarkedFace& f : data.faces) {
        connectivity.insert(connectivity.end(), f.v.begin(), f.v.end());
        offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    }
    auto cell_array = Ptr<vtkCellArray>::New();
    cell_array->SetData(make_array<vtkTypeInt64Array>("offsets", 1, offsets),
                        make_array<vtkTypeInt64Array>("connectivity", 1, connectivity));
    std::vector<unsigned char> type_values(nt, kVtkTetra);
    type_values.resize(nt + nf, kVtkTriangle);

    auto grid = Ptr<vtkUnstructuredGrid>::New();
    grid->SetPoints(points);
    grid->SetCells(make_array<vtkUnsignedCharArray>("types", 1, type_values), cell_array);
    return grid;
}

void add_known_arrays(vtkUnstructuredGrid* grid, const MeshData& data) {
    const std::size_t nt = data.tets.size(), nf = data.faces.size();
    if (!data.tet_labels.empty()) {
        std::vector<int> labels = data.tet_labels;
        labels.resize(nt + nf, 0);
        grid->GetCellData()->AddArray(make_array<vtkIntArray>("label", 1, labels));
    }
    if (nf > 0) {
        std::vector<int> markers(nt, 0);
        for (const MarkedFace& f : data.faces) markers.push_back(f.marker);
        grid->GetCellData()->AddArray(make_array<vtkIntArray>("marker", 1, markers));
    }
    if (!data.point_markers.empty()) {
        grid->GetPointData()->AddArray(make_array<vtkIntArray>("point_marker", 1, data.point_markers));
    }
}

void check_named(const std::string& path, const NamedArray& a, std::size_t tuples, const char* what) {
    if (a.name.empty()) throw IoError(path, 0, std::string(what) + " array without a name");
    if (a.components < 1) throw IoError(path, 0, std::string(what) + " array '" + a.name + "' has no components");
    if (a.values.size() != tuples * static_cast<std::size_t>(a.components)) {
        throw IoError(path, 0,
                      std::string(what) + " array '" + a.name + "' has " + std::to_string(a.values.size()) +
                          " values, expected " + std::to_string(tuples) + " x " + std::to_string(a.components));
    }
}

void add_user_arrays(const std::string& path, vtkUnstructuredGrid* grid, const MeshData& data,
                     const std::vector<NamedArray>& cell_data, const std::vector<NamedArray>& point_data) {
    const std::size_t nt = data.tets.size(), ncells = nt + data.faces.size();
    for (const NamedArray& a : cell_data) {
        const std::size_t comps = a.components > 0 ? static_cast<std::size_t>(a.components) : 1;
        const bool per_tet = a.values.size() == nt * comps && ncells != nt;
        check_named(path, a, per_tet ? nt : ncells, "cell");
        std::vector<double> values = a.values;
        values.resize(ncells * comps, 0.0);
        grid->GetCellData()->AddArray(make_array<vtkDoubleArray>(a.name.c_str(), a.components, values));
    }
    for (const NamedArray& a : point_data) {
        check_named(path, a, data.points.size(), "point");
        grid->GetPointData()->AddArray(make_array<vtkDoubleArray>(a.name.c_str(), a.components, a.values));
    }
}

/// VTK writes each piece of a file with its own copy of the points the
/// piece's cells use; the reader appends them. Points of equal coordinates
/// are one vertex again (the first copy's marker), so that the pieces'
/// shared faces are interior faces and not a crack in the mesh.
void merge_piece_points(MeshData& data) {
    std::map<std::array<double, 3>, VertexId> first;
    std::vector<VertexId> renumber(data.points.size());
    std::vector<Vec3> points;
    std::vector<int> markers;
    for (std::size_t i = 0; i < data.points.size(); ++i) {
        const Vec3& p = data.points[i];
        if (!p.allFinite()) {  // never a map key (NaN has no order); refused later by name
            renumber[i] = static_cast<VertexId>(points.size());
            points.push_back(p);
            if (!data.point_markers.empty()) markers.push_back(data.point_markers[i]);
            continue;
        }
        const auto [it, added] = first.emplace(std::array<double, 3>{p.x(), p.y(), p.z()}, static_cast<VertexId>(points.size()));
        renumber[i] = it->second;
        if (!added) continue;
        points.push_back(p);
        if (!data.point_markers.empty()) markers.push_back(data.point_markers[i]);
    }
    for (TetVertices& t : data.tets)
        for (VertexId& v : t) v = renumber[static_cast<std::size_t>(v)];
    for (MarkedFace& f : data.faces)
        for (VertexId& v : f.v) v = renumber[static_cast<std::size_t>(v)];
    data.points = std::move(points);
    data.point_markers = std::move(markers);
}

}  // namespace

MeshData read_vtu(const std::string& path) {
    check_readable(path);
    auto errors = Ptr<VtkErrorCapture>::New();
    auto reader = Ptr<vtkXMLUnstructuredGridReader>::New();
    errors->watch(reader);
    errors->watch(reader->GetExecutive());
    reader->SetReaderErrorObserver(errors);
    reader->SetParserErrorObserver(errors);
    if (!reader->CanReadFile(path.c_str())) throw IoError(path, 0, "not a VTK XML UnstructuredGrid file");
    const VtuLayout layout = check_before_vtk_reads(path);
    reader->SetFileName(path.c_str());
    try {
        reader->Update();
    } catch (const std::exception& e) {
        // Corrupt sizes inside the data make VTK attempt absurd allocations.
        throw IoError(path, 0, std::string("unreadable VTU file: corrupt data (") + e.what() + ")");
    }
    if (errors->failed()) throw IoError(path, 0, "unreadable VTU file: " + errors->message());
    if (reader->GetErrorCode() != vtkErrorCode::NoError) {
        throw IoError(path, 0, std::string("unreadable VTU file: ") + vtk_error_text(reader->GetErrorCode()));
    }
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (!grid) throw IoError(path, 0, "unreadable VTU file: no unstructured grid");
    MeshData data = vtk_to_mesh(path, grid_to_cells(path, grid));
    if (layout.pieces > 1) merge_piece_points(data);
    return data;
}

void write_vtu_file(const std::string& path, const MeshData& data, const std::vector<NamedArray>& cell_data,
                    const std::vector<NamedArray>& point_data) {
    check_for_write(path, data);
    Ptr<vtkUnstructuredGrid> grid = make_grid(data);
    add_known_arrays(grid, data);
    add_user_arrays(path, grid, data, cell_data, point_data);

    AtomicFiles files({path});
    auto errors = Ptr<VtkErrorCapture>::New();
    auto writer = Ptr<vtkXMLUnstructuredGridWriter>::New();
    errors->watch(writer);
    errors->watch(writer->GetExecutive());
    writer->SetInputData(grid);
    writer->SetFileName(files.temp(0).c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToNone();
    writer->SetHeaderTypeToUInt64();
    int ok = 0;
    try {
        ok = writer->Write();
    } catch (const std::exception& e) {
        throw IoError(path, 0, std::string("VTU write failed: ") + e.what());
    }
    if (errors->failed()) throw IoError(path, 0, "VTU write failed: " + errors->message());
    if (ok != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
        throw IoError(path, 0, std::string("VTU write failed: ") + vtk_error_text(writer->GetErrorCode()));
    }
    files.commit();
}

}  // namespace remesh::io

// VTK XML unstructured grid (.vtu) reading and writing through VTK.
#include "io/formats.hpp"
#include "io/text_input.hpp"
#include "io/text_output.hpp"
#include "io/vtk_cells.hpp"
#include "io/vtk_support.hpp"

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

#include <algorithm>
#include <charconv>
#include <cstring>
#include <string>
#include <string_view>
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

/// A complete VTK XML file ends with its closing tag; VTK itself does not
/// always notice when the last appended array is cut short.
void check_complete(const std::string& path) {
    if (read_file_tail(path, 256).find("</VTKFile>") == std::string::npos) {
        throw IoError(path, 0, "truncated VTU file (no closing </VTKFile> tag)");
    }
}

/// Sum of the integer attribute `name="N"` over the tags of `header` ("" -> -1 if absent).
long sum_attribute(std::string_view header, std::string_view name) {
    long total = -1;
    for (std::size_t at = header.find(name); at != std::string_view::npos; at = header.find(name, at + 1)) {
        const std::size_t open = at + name.size();
        if (header.substr(open, 2) != "=\"") continue;
        long value = -1;
        const char* first = header.data() + open + 2;
        const auto [ptr, ec] = std::from_chars(first, header.data() + header.size(), value);
        if (ec != std::errc() || value < 0) return -1;
        total = (total < 0 ? 0 : total) + std::min(value, 1L << 50);
    }
    return total;
}

/// VTK allocates the arrays from the Piece sizes before reading any data, so
/// a corrupt NumberOfPoints/NumberOfCells must be caught first: each point
/// needs at least 12 bytes and each cell 2 (times zlib's maximal ratio if
/// the file is compressed).
void check_piece_sizes(const std::string& path) {
    const FileText text = read_file_head(path, 1 << 20);
    const std::string_view header = text.view().substr(0, text.view().find("<AppendedData"));
    const auto bytes = static_cast<double>(file_size(path));
    const double ratio = header.find("compressor=") != std::string_view::npos ? 1100.0 : 1.0;
    const long points = sum_attribute(header, "NumberOfPoints");
    const long cells = sum_attribute(header, "NumberOfCells");
    if (points > 0 && 12.0 * static_cast<double>(points) > bytes * ratio) {
        throw IoError(path, 0,
                      "NumberOfPoints=" + std::to_string(points) + " is too large for the file size (corrupt file?)");
    }
    if (cells > 0 && 2.0 * static_cast<double>(cells) > bytes * ratio) {
        throw IoError(path, 0,
                      "NumberOfCells=" + std::to_string(cells) + " is too large for the file size (corrupt file?)");
    }
}

/// The value of attribute `name="..."` in the tag starting at `tag` ("" if absent).
std::string_view tag_attribute(std::string_view header, std::size_t tag, std::string_view name) {
    const std::size_t close = header.find('>', tag);
    const std::string_view text = header.substr(tag, close == std::string_view::npos ? close : close - tag);
    for (std::size_t at = text.find(name); at != std::string_view::npos; at = text.find(name, at + 1)) {
        const bool word = at > 0 && (text[at - 1] == ' ' || text[at - 1] == '\t' || text[at - 1] == '\n');
        if (!word || text.substr(at + name.size(), 2) != "=\"") continue;
        const std::size_t begin = at + name.size() + 2, end = text.find('"', begin);
        return end == std::string_view::npos ? std::string_view() : text.substr(begin, end - begin);
    }
    return {};
}

/// VTK 9.1 dereferences a null pointer (SIGSEGV) when a CellData section
/// holds two arrays of the same name; PointData ones are ambiguous for the
/// size and tensor readers. Such files are refused before VTK reads them.
void check_unique_array_names(const std::string& path, std::string_view header) {
    for (const std::string_view section : {"CellData", "PointData"}) {
        const std::string open = "<" + std::string(section), close = "</" + std::string(section) + ">";
        for (std::size_t begin = header.find(open); begin != std::string_view::npos; begin = header.find(open, begin + 1)) {
            const std::size_t end = std::min(header.find(close, begin), header.size());
            std::vector<std::string_view> names;
            for (std::size_t tag = header.find("<DataArray", begin); tag < end; tag = header.find("<DataArray", tag + 1)) {
                const std::string_view name = tag_attribute(header, tag, "Name");
                if (std::find(names.begin(), names.end(), name) != names.end())
                    throw IoError(path, 0, "two " + std::string(section) + " arrays named '" + std::string(name) + "'");
                names.push_back(name);
            }
        }
    }
}

/// The XML before the appended data (the whole file if that does not start
/// within the first MiB), for the checks that must run before VTK's reader.
std::string xml_header(const std::string& path) {
    const FileText head = read_file_head(path, 1 << 20);
    const std::size_t appended = head.view().find("<AppendedData");
    if (appended != std::string_view::npos) return std::string(head.view().substr(0, appended));
    if (file_size(path) <= head.view().size()) return std::string(head.view());
    return std::string(read_file(path).view());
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
    check_complete(path);
    check_piece_sizes(path);
    check_unique_array_names(path, xml_header(path));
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
    return vtk_to_mesh(path, grid_to_cells(path, grid));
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

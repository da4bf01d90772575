#include "io/vtk_support.hpp"

#include "io/text_input.hpp"

#include <remesh/error.hpp>

#include <vtkCellArray.h>
#include <vtkErrorCode.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <cstring>

#include <sstream>
#include <vector>

namespace remesh::io {

namespace {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "points are copied as packed xyz triples");

std::vector<int> int_array(const std::string& path, vtkDataArray* array, const char* what) {
    std::vector<int> out(static_cast<std::size_t>(array->GetNumberOfTuples()));
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double v = array->GetComponent(static_cast<vtkIdType>(i), 0);
        if (!to_int_exact(v, out[i])) {
            throw IoError(path, 0,
                          std::string(what) + " array '" + array->GetName() + "' has non-integer value " +
                              std::to_string(v) + " at index " + std::to_string(i));
        }
    }
    return out;
}

std::vector<std::int64_t> id_array(vtkDataArray* array) {
    std::vector<std::int64_t> out(array ? static_cast<std::size_t>(array->GetNumberOfValues()) : 0);
    for (std::size_t i = 0; i < out.size(); ++i) {
        out[i] = static_cast<std::int64_t>(array->GetComponent(static_cast<vtkIdType>(i), 0));
    }
    return out;
}

void extract_points(vtkUnstructuredGrid* grid, VtkCells& cells) {
    vtkPoints* points = grid->GetPoints();
    if (!points) return;
    vtkDataArray* array = points->GetData();
    cells.points.resize(static_cast<std::size_t>(points->GetNumberOfPoints()));
    if (auto* d = vtkDoubleArray::SafeDownCast(array); d && d->GetNumberOfComponents() == 3) {
        if (!cells.points.empty())
            std::memcpy(static_cast<void*>(cells.points.data()), d->GetPointer(0),
                        3 * sizeof(double) * cells.points.size());
        return;
    }
    for (std::size_t i = 0; i < cells.points.size(); ++i) {
        for (int c = 0; c < 3; ++c) cells.points[i][c] = array->GetComponent(static_cast<vtkIdType>(i), c);
    }
}

void extract_cells(vtkUnstructuredGrid* grid, VtkCells& cells) {
    vtkCellArray* array = grid->GetCells();
    vtkUnsignedCharArray* types = grid->GetCellTypesArray();
    if (!array || !types) return;
    cells.types.assign(types->GetPointer(0), types->GetPointer(0) + types->GetNumberOfValues());
    cells.offsets = id_array(array->GetOffsetsArray());
    if (cells.offsets.empty()) cells.offsets.push_back(0);
    cells.connectivity = id_array(array->GetConnectivityArray());
}

void extract_arrays(const std::string& path, vtkUnstructuredGrid* grid, VtkCells& cells) {
    vtkCellData* cd = grid->GetCellData();
    for (int i = 0; cd && i < cd->GetNumberOfArrays(); ++i) {
        vtkDataArray* array = cd->GetArray(i);
        if (!array || !array->GetName()) continue;
        if (is_label_name(array->GetName()) && cells.labels.empty()) cells.labels = int_array(path, array, "cell");
        if (is_marker_name(array->GetName()) && cells.markers.empty()) cells.markers = int_array(path, array, "cell");
    }
    vtkPointData* pd = grid->GetPointData();
    for (int i = 0; pd && i < pd->GetNumberOfArrays(); ++i) {
        vtkDataArray* array = pd->GetArray(i);
        if (!array || !array->GetName() || !is_point_marker_name(array->GetName())) continue;
        if (cells.point_markers.empty()) cells.point_markers = int_array(path, array, "point");
    }
}

}  // namespace

void VtkErrorCapture::Execute(vtkObject*, unsigned long event, void* call_data) {
    if (event != vtkCommand::ErrorEvent) return;
    if (!m_failed && call_data) m_message = clean_vtk_message(static_cast<const char*>(call_data));
    m_failed = true;
}

void VtkErrorCapture::watch(vtkObject* object) {
    if (!object) return;
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
}

std::string vtk_error_text(unsigned long code) {
    switch (code) {
        case vtkErrorCode::NoError:
            return "no error";
        case vtkErrorCode::FileNotFoundError:
            return "file not found";
        case vtkErrorCode::CannotOpenFileError:
            return "cannot open file";
        case vtkErrorCode::UnrecognizedFileTypeError:
            return "unrecognized file type";
        case vtkErrorCode::PrematureEndOfFileError:
            return "premature end of file";
        case vtkErrorCode::FileFormatError:
            return "file format error";
        case vtkErrorCode::NoFileNameError:
            return "no file name";
        case vtkErrorCode::OutOfDiskSpaceError:
            return "out of disk space";
        default:
            return "VTK error code " + std::to_string(code);
    }
}

std::string clean_vtk_message(const std::string& raw) {
    std::istringstream in(raw);
    std::string line, text;
    while (std::getline(in, line)) {
        if (line.empty() || line.rfind("ERROR: In ", 0) == 0 || line.rfind("Warning: In ", 0) == 0) continue;
        // "vtkClassName (0x1234): message"
        const auto mark = line.find("): ");
        if (line.rfind("vtk", 0) == 0 && mark != std::string::npos) line = line.substr(mark + 3);
        if (!text.empty()) text += ' ';
        text += line;
    }
    return text.empty() ? std::string("VTK reported an error") : text;
}

VtkCells grid_to_cells(const std::string& path, vtkUnstructuredGrid* grid) {
    VtkCells cells;
    extract_points(grid, cells);
    extract_cells(grid, cells);
    extract_arrays(path, grid, cells);
    return cells;
}

}  // namespace remesh::io

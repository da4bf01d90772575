// Reading one per-vertex point array from a VTU file (see vtu_point_array.hpp).
#include "io/vtu_point_array.hpp"

#include <remesh/error.hpp>

#include "io/vtk_support.hpp"

#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>

namespace remesh::io {

bool has_vtu_extension(const std::string& path) {
    if (path.size() < 4) return false;
    std::string ext = path.substr(path.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext == ".vtu";
}

PointArray read_vtu_point_array(const std::string& path, const std::string& wanted, std::size_t vertices,
                                const PointArraySpec& spec) {
    auto errors = vtkSmartPointer<VtkErrorCapture>::New();
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    errors->watch(reader);
    errors->watch(reader->GetExecutive());
    reader->SetReaderErrorObserver(errors);
    reader->SetParserErrorObserver(errors);
    reader->SetFileName(path.c_str());
    reader->Update();
    if (errors->failed()) throw IoError(path, 0, "unreadable VTU file: " + errors->message());
    vtkUnstructuredGrid* grid = reader->GetOutput();
    vtkPointData* pd = grid ? grid->GetPointData() : nullptr;
    if (!pd) throw IoError(path, 0, "no point data");
    auto accepted = [&](int nc) { return std::find(spec.components.begin(), spec.components.end(), nc) != spec.components.end(); };
    vtkDataArray* array = nullptr;
    std::string names;
    std::vector<vtkDataArray*> candidates;
    for (int i = 0; i < pd->GetNumberOfArrays(); ++i) {
        vtkDataArray* a = pd->GetArray(i);
        if (!a) continue;
        const std::string name = a->GetName() ? a->GetName() : "";
        names += (names.empty() ? "" : ", ") + ("'" + name + "'");
        if (!wanted.empty()) {
            if (name == wanted) array = a;
            continue;
        }
        // A default name picks the array even with the wrong component count,
        // so that the error below says what is wrong with it.
        if (std::find(spec.default_names.begin(), spec.default_names.end(), name) != spec.default_names.end()) array = a;
        if (accepted(a->GetNumberOfComponents())) candidates.push_back(a);
    }
    if (!wanted.empty() && !array)
        throw IoError(path, 0, "no point array '" + wanted + "' (point arrays: " + (names.empty() ? "none" : names) + ")");
    if (!array) {
        if (candidates.size() != 1)
            throw IoError(path, 0,
                          "cannot tell which point array holds the " + spec.content + " (point arrays: " +
                              (names.empty() ? std::string("none") : names) + "); " + spec.naming_hint +
                              " or choose one");
        array = candidates.front();
    }
    PointArray out;
    out.name = array->GetName() ? array->GetName() : "";
    out.components = array->GetNumberOfComponents();
    if (!accepted(out.components))
        throw IoError(path, 0, "point array '" + out.name + "' has " + std::to_string(out.components) +
                                   " components, expected " + spec.expected_components);
    if (static_cast<std::size_t>(array->GetNumberOfTuples()) != vertices)
        throw IoError(path, 0, "point array '" + out.name + "' has " + std::to_string(array->GetNumberOfTuples()) +
                                   " values, expected " + std::to_string(vertices) + " (one per vertex)");
    out.values.resize(vertices * static_cast<std::size_t>(out.components));
    for (std::size_t i = 0; i < vertices; ++i)
        for (int k = 0; k < out.components; ++k)
            out.values[i * out.components + k] = array->GetComponent(static_cast<vtkIdType>(i), k);
    return out;
}

}  // namespace remesh::io

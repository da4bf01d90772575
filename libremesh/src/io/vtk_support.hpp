#pragma once
/// @file vtk_support.hpp
/// @brief Private: capture of VTK error events, so that VTK readers and
/// writers never print and their failures become IoError messages.

#include "io/vtk_cells.hpp"

#include <vtkCommand.h>
#include <vtkObject.h>

#include <string>

class vtkUnstructuredGrid;

namespace remesh::io {

/// @brief Records the first VTK error (warnings are swallowed).
class VtkErrorCapture : public vtkCommand {
public:
    static VtkErrorCapture* New() { return new VtkErrorCapture; }

    void Execute(vtkObject*, unsigned long event, void* call_data) override;

    /// @brief Observes errors and warnings of `object`.
    void watch(vtkObject* object);
    bool failed() const { return m_failed; }
    /// @brief The first error as one clean line ("" if none).
    const std::string& message() const { return m_message; }

private:
    VtkErrorCapture() = default;
    bool m_failed = false;
    std::string m_message;
};

/// @brief Text for a vtkErrorCode value (without linking vtkCommonMisc).
std::string vtk_error_text(unsigned long code);

/// @brief Strips VTK's "ERROR: In file, line N" and "Class (0x...): " decorations.
std::string clean_vtk_message(const std::string& raw);

/// @brief Copies points, cells and the known label/marker arrays of a grid.
/// @throws IoError(path, 0, ...) if a known array has a non-integer value.
VtkCells grid_to_cells(const std::string& path, vtkUnstructuredGrid* grid);

}  // namespace remesh::io

#pragma once
// What every fuzz target checks, and the scratch files of the targets whose
// readers take paths. A target passes an input if it gives either a valid
// result (a mesh that passes the consistency checker) or one of the
// documented exceptions (remesh::Error and its subclasses, which the CLI
// maps to exit 2). Anything else — another exception, a failed check, a
// sanitizer report, an allocation beyond -malloc_limit_mb — is a finding:
// the target aborts (uncaught exceptions end in std::terminate, which
// libFuzzer reports as a crash with the input saved).
#include <remesh/mesh_data.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace remesh::fuzz {

/// The input bytes as text.
inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

/// Prints `what` and aborts: the finding libFuzzer saves.
[[noreturn]] void finding(const std::string& what);

/// A mesh a reader accepted must either be rejected by TetMesh::from_data
/// with InvalidMeshError (a documented error) or give a mesh that passes
/// check_mesh; anything else is a finding.
void check_read_mesh(const MeshData& data);

/// A file in a per-process scratch directory (TMPDIR or /tmp), rewritten
/// with every input, for the readers that only take paths. `name` sets the
/// file name and so the format (e.g. "input.vtu").
class ScratchFile {
public:
    explicit ScratchFile(const std::string& name);
    /// Removes the file and the directory (if empty).
    ~ScratchFile();
    ScratchFile(const ScratchFile&) = delete;
    ScratchFile& operator=(const ScratchFile&) = delete;
    /// Writes the bytes (replacing the previous input) and returns the path.
    const std::string& write(std::string_view bytes) const;
    const std::string& path() const { return m_path; }

private:
    std::string m_path;
};

}  // namespace remesh::fuzz

#include "fuzz_support.hpp"

#include <remesh/error.hpp>
#include <remesh/mesh_check.hpp>
#include <remesh/tet_mesh.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace remesh::fuzz {

void finding(const std::string& what) {
    std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
    std::abort();
}

void check_read_mesh(const MeshData& data) {
    TetMesh mesh;
    try {
        // One thread: the fuzzers run one input at a time, and the result
        // does not depend on the thread count.
        mesh = TetMesh::from_data(data, nullptr, 1);
    } catch (const InvalidMeshError&) {
        return;  // documented: the reader's data are not a valid mesh
    }
    const CheckReport report = check_mesh(mesh);
    if (!report.ok()) finding("accepted mesh fails check_mesh:\n" + report.to_string());
}

namespace {

std::string scratch_directory() {
    const char* tmp = std::getenv("TMPDIR");
    std::string dir = std::string(tmp && *tmp ? tmp : "/tmp") + "/remesh-fuzz-" + std::to_string(::getpid());
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) finding("cannot create the scratch directory " + dir);
    return dir;
}

}  // namespace

ScratchFile::ScratchFile(const std::string& name) : m_path(scratch_directory() + "/" + name) {}

ScratchFile::~ScratchFile() {
    ::unlink(m_path.c_str());
    ::rmdir(m_path.substr(0, m_path.rfind('/')).c_str());
}

const std::string& ScratchFile::write(std::string_view bytes) const {
    const int fd = ::open(m_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0) finding("cannot write the scratch file " + m_path);
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) finding("cannot write the scratch file " + m_path);
        done += static_cast<std::size_t>(n);
    }
    ::close(fd);
    return m_path;
}

}  // namespace remesh::fuzz

#include "io/text_output.hpp"

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <random>
#include <sys/stat.h>
#include <unistd.h>

namespace remesh::io {

namespace {

constexpr std::size_t kBufferSize = std::size_t(1) << 20;

std::uint64_t random_seed() {
    try {
        std::random_device device;
        return (std::uint64_t(device()) << 32) ^ device();
    } catch (...) {
        return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
    }
}

std::string directory_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string(".") : path.substr(0, slash + 1);
}

/// Creates a new empty file "target.tmp-XXXXXXXX"; returns its name.
std::string create_temp(const std::string& target, std::mt19937_64& rng) {
    char suffix[16];
    int error = 0;
    for (int attempt = 0; attempt < 100; ++attempt) {
        std::snprintf(suffix, sizeof suffix, ".tmp-%08x", static_cast<unsigned>(rng() & 0xffffffffu));
        const std::string name = target + suffix;
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) {
            ::close(fd);
            return name;
        }
        error = errno;
        if (error != EEXIST) break;
    }
    throw IoError(target, 0, "cannot create a file in '" + directory_of(target) + "': " + std::strerror(error));
}

}  // namespace

AtomicFiles::AtomicFiles(std::vector<std::string> targets) : m_targets(std::move(targets)) {
    std::mt19937_64 rng(random_seed());
    m_temps.reserve(m_targets.size());
    try {
        for (const auto& target : m_targets) {
            struct stat st {};
            if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
                throw IoError(target, 0, "cannot write: the path is a directory");
            }
            m_temps.push_back(create_temp(target, rng));
        }
    } catch (...) {
        // The destructor does not run for a throwing constructor.
        for (const auto& temp : m_temps) ::unlink(temp.c_str());
        throw;
    }
}

AtomicFiles::~AtomicFiles() {
    for (const auto& temp : m_temps) {
        if (!temp.empty()) ::unlink(temp.c_str());
    }
}

void AtomicFiles::commit() {
    for (const auto& target : m_targets) {
        struct stat st {};
        if (::stat(target.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
            throw IoError(target, 0, "cannot write: the path is a directory");
        }
    }
    for (std::size_t i = 0; i < m_targets.size(); ++i) {
        if (::rename(m_temps[i].c_str(), m_targets[i].c_str()) != 0) {
            throw IoError(m_targets[i], 0, std::string("cannot replace the file: ") + std::strerror(errno));
        }
        m_temps[i].clear();
    }
}

TextWriter::TextWriter(const std::string& file, const std::string& target) : m_target(target), m_buffer(kBufferSize) {
    m_fd = ::open(file.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (m_fd < 0) throw IoError(m_target, 0, std::string("cannot open for writing: ") + std::strerror(errno));
}

TextWriter::~TextWriter() {
    if (m_fd >= 0) ::close(m_fd);
}

void TextWriter::put(std::string_view s) {
    while (!s.empty()) {
        if (m_used == m_buffer.size()) flush();
        const std::size_t n = std::min(s.size(), m_buffer.size() - m_used);
        std::memcpy(m_buffer.data() + m_used, s.data(), n);
        m_used += n;
        s.remove_prefix(n);
    }
}

void TextWriter::put_int(long value) {
    reserve(24);
    char* p = m_buffer.data() + m_used;
    m_used = static_cast<std::size_t>(std::to_chars(p, p + 24, value).ptr - m_buffer.data());
}

void TextWriter::put_double(double value) {
    reserve(32);
    char* p = m_buffer.data() + m_used;
    m_used =
        static_cast<std::size_t>(std::to_chars(p, p + 32, value, std::chars_format::general, 17).ptr - m_buffer.data());
}

void TextWriter::flush() {
    std::size_t done = 0;
    while (done < m_used) {
        const ssize_t n = ::write(m_fd, m_buffer.data() + done, m_used - done);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw IoError(m_target, 0, std::string("write failed: ") + std::strerror(errno));
        }
        done += static_cast<std::size_t>(n);
    }
    m_used = 0;
}

void TextWriter::finish() {
    flush();
    const int fd = m_fd;
    m_fd = -1;
    if (::close(fd) != 0) throw IoError(m_target, 0, std::string("write failed: ") + std::strerror(errno));
}

}  // namespace remesh::io

#pragma once
/// @file text_output.hpp
/// @brief Private helpers of the writers: atomic multi-file output through
/// temporary files, and a fast buffered text writer.

#include <remesh/error.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace remesh::io {

/// @brief A set of output files written atomically. The constructor creates
/// one empty temporary file `target.tmp-XXXXXXXX` next to each target; commit()
/// renames all of them over their targets. Temporaries not renamed are
/// removed by the destructor, so a failed write leaves nothing behind.
class AtomicFiles {
public:
    /// @throws IoError if a temporary file cannot be created.
    explicit AtomicFiles(std::vector<std::string> targets);
    ~AtomicFiles();
    AtomicFiles(const AtomicFiles&) = delete;
    AtomicFiles& operator=(const AtomicFiles&) = delete;

    const std::string& target(std::size_t i) const { return m_targets[i]; }
    const std::string& temp(std::size_t i) const { return m_temps[i]; }

    /// @brief Renames every temporary over its target.
    /// @throws IoError if a target is a directory or a rename fails.
    void commit();

private:
    std::vector<std::string> m_targets;
    std::vector<std::string> m_temps;  // "" once renamed or never created
};

/// @brief Buffered writer of text to a (temporary) file; errors are reported
/// as IoError naming the final target.
class TextWriter {
public:
    /// @brief Opens (truncates) `file`; `target` names the file in errors.
    TextWriter(const std::string& file, const std::string& target);
    ~TextWriter();
    TextWriter(const TextWriter&) = delete;
    TextWriter& operator=(const TextWriter&) = delete;

    void put(std::string_view s);
    void put(char c) {
        if (m_used == m_buffer.size()) flush();
        m_buffer[m_used++] = c;
    }
    void put_int(long value);
    /// @brief Writes value as printf("%.17g") does (exact round trip).
    void put_double(double value);
    /// @brief Flushes and closes the file.
    /// @throws IoError on a write or close error.
    void finish();

private:
    void flush();
    void reserve(std::size_t n) {
        if (m_buffer.size() - m_used < n) flush();
    }

    std::string m_target;
    int m_fd = -1;
    std::vector<char> m_buffer;
    std::size_t m_used = 0;
};

}  // namespace remesh::io

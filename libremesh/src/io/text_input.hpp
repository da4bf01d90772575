#pragma once
/// @file text_input.hpp
/// @brief Private helpers of the text readers: whole-file loading and a
/// hand-written tokenizer with cheap line tracking and IoError reporting.

#include <remesh/error.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

namespace remesh::io {

/// @brief The contents of a file in one uninitialised-then-filled buffer
/// (no zero fill, no copy).
class FileText {
public:
    FileText() = default;
    FileText(std::unique_ptr<char[]> data, std::size_t size) : m_data(std::move(data)), m_size(size) {}
    std::string_view view() const { return {m_data.get(), m_size}; }
    operator std::string_view() const { return view(); }

private:
    std::unique_ptr<char[]> m_data;
    std::size_t m_size = 0;
};

/// @brief Whole contents of a file.
/// @throws IoError(path, 0, ...) if it cannot be opened or read.
FileText read_file(const std::string& path);

/// @brief The first (up to) n bytes of a file.
/// @throws IoError(path, 0, ...) if it cannot be read.
FileText read_file_head(const std::string& path, std::size_t n);

/// @brief Size of a file in bytes (0 if it cannot be determined).
std::size_t file_size(const std::string& path);

/// @brief The last (up to) n bytes of a file.
/// @throws IoError(path, 0, ...) if it cannot be read.
std::string read_file_tail(const std::string& path, std::size_t n);

/// @brief Throws IoError(path, 0, reason) unless `path` can be opened for reading.
void check_readable(const std::string& path);

/// @brief True if `path` names an existing regular file (or a link to one).
bool is_regular_file(const std::string& path);

/// @brief Tokenizer over an in-memory text. Tokens are maximal runs of
/// non-blank characters; with `hash_comments`, '#' starts a comment that runs
/// to the end of the line. Every error is an IoError with the line of the
/// offending token (or of the end of input).
class Tokenizer {
public:
    /// @param first_line line number of the start of `text` (when it is a suffix of the file).
    Tokenizer(const std::string& path, std::string_view text, bool hash_comments, long first_line = 1);

    /// @brief Skips blanks, newlines and comments. False at end of input.
    bool skip_space();
    /// @brief Skips blanks and a comment without leaving the current line.
    /// True if another token follows on this line.
    bool more_on_line();
    /// @brief Throws unless the rest of the current line is blank.
    void expect_line_end(const char* what);
    /// @brief Skips the rest of the current line (newline included).
    void skip_line();
    /// @brief True if the read position is at the start of a line.
    bool at_line_start() const;
    /// @brief True if the input continues with `prefix` right at the read position.
    bool starts_with(std::string_view prefix) const;
    /// @brief Consumes n raw bytes (binary data); newlines in them still count.
    /// @throws IoError "unexpected end of file while reading <what>" if fewer remain.
    const char* take_bytes(std::size_t n, const char* what);

    /// @brief Next token, crossing lines; throws at end of input.
    std::string_view next(const char* what);
    /// @brief The next token (crossing lines) without consuming it; "" at end of input.
    std::string_view peek();
    /// @brief Next token on the current line; throws if the line has ended.
    std::string_view next_on_line(const char* what);

    /// @brief Next token as a long / int / double (crossing lines or not).
    long next_long(const char* what, bool same_line = false);
    int next_int(const char* what, bool same_line = false);
    double next_double(const char* what, bool same_line = false);
    /// @brief As next_double, but NaN and infinities are errors.
    double next_finite(const char* what, bool same_line = false);
    /// @brief A non-negative element count. Counts above 65536 must fit into
    /// the rest of the input at `tokens_per_record` tokens per element (so a
    /// corrupt header cannot trigger a huge allocation).
    long next_count(const char* what, int tokens_per_record, bool same_line = false);

    /// @brief Converts a token; errors are reported at the last token's line.
    long to_long(std::string_view token, const char* what) const;
    double to_double(std::string_view token, const char* what) const;

    /// @brief Line of the most recent token (1-based).
    long token_line() const { return m_token_line; }
    /// @brief Line of the read position (1-based).
    long line() const { return m_line; }
    /// @brief Bytes not yet consumed.
    std::size_t remaining() const { return static_cast<std::size_t>(m_end - m_pos); }
    const std::string& path() const { return m_path; }

    /// @brief Throws IoError(path, line, message).
    [[noreturn]] void fail(long line, const std::string& message) const;
    /// @brief Throws IoError at the line of the most recent token.
    [[noreturn]] void fail_token(const std::string& message) const { fail(m_token_line, message); }
    /// @brief Throws "unexpected end of file while reading <what>".
    [[noreturn]] void fail_eof(const char* what) const;

private:
    std::string_view take_token();

    std::string m_path;
    const char* m_begin;
    const char* m_pos;
    const char* m_end;
    long m_line = 1;
    long m_token_line = 1;
    bool m_hash_comments;
};

/// @brief A token for an error message: quoted, at most 40 characters,
/// non-printable bytes replaced by '?'.
std::string quoted(std::string_view token);

/// @brief Case-insensitive ASCII comparison.
bool iequals(std::string_view a, std::string_view b);

/// @brief Converts an integral double to int.
/// @return false if x is not an integer in the range of int.
bool to_int_exact(double x, int& out);

}  // namespace remesh::io

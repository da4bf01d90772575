#include "io/text_input.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace remesh::io {

namespace {

/// Closes a file descriptor on scope exit.
struct FdGuard {
    int fd;
    ~FdGuard() {
        if (fd >= 0) ::close(fd);
    }
};

/// Character classes: 1 = blank, 2 = newline, 4 = '#', 8 = NUL (treated as blank).
struct CharTable {
    unsigned char cls[256] = {};
    constexpr CharTable() {
        cls[static_cast<unsigned char>(' ')] = 1;
        cls[static_cast<unsigned char>('\t')] = 1;
        cls[static_cast<unsigned char>('\r')] = 1;
        cls[static_cast<unsigned char>('\v')] = 1;
        cls[static_cast<unsigned char>('\f')] = 1;
        cls[0] = 1;
        cls[static_cast<unsigned char>('\n')] = 2;
        cls[static_cast<unsigned char>('#')] = 4;
    }
};
constexpr CharTable kChars;

inline unsigned char char_class(char c) { return kChars.cls[static_cast<unsigned char>(c)]; }
bool is_blank(char c) { return char_class(c) == 1; }

}  // namespace

FileText read_file(const std::string& path) {
    FdGuard guard{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (guard.fd < 0) throw IoError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(guard.fd, &st) != 0) throw IoError(path, 0, std::string("cannot stat file: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw IoError(path, 0, "is a directory, not a mesh file");
    // The size is only a hint (the file may change, or not be a regular file).
    // One spare byte lets the final read() report end of file without a regrow.
    std::size_t capacity = (S_ISREG(st.st_mode) ? static_cast<std::size_t>(st.st_size) : 0) + 1;
    std::unique_ptr<char[]> data(new char[capacity]);
    std::size_t used = 0;
    for (;;) {
        if (used == capacity) {
            const std::size_t grown = std::max<std::size_t>(2 * capacity, 1 << 16);
            std::unique_ptr<char[]> bigger(new char[grown]);
            std::memcpy(bigger.get(), data.get(), used);
            data = std::move(bigger);
            capacity = grown;
        }
        const ssize_t got = ::read(guard.fd, data.get() + used, capacity - used);
        if (got == 0) break;
        if (got < 0) {
            if (errno == EINTR) continue;
            throw IoError(path, 0, std::string("cannot read file: ") + std::strerror(errno));
        }
        used += static_cast<std::size_t>(got);
    }
    return FileText(std::move(data), used);
}

FileText read_file_head(const std::string& path, std::size_t n) {
    FdGuard guard{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (guard.fd < 0) throw IoError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    std::unique_ptr<char[]> data(new char[n]);
    std::size_t used = 0;
    while (used < n) {
        const ssize_t got = ::read(guard.fd, data.get() + used, n - used);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw IoError(path, 0, std::string("cannot read file: ") + std::strerror(errno));
        if (got == 0) break;
        used += static_cast<std::size_t>(got);
    }
    return FileText(std::move(data), used);
}

std::size_t file_size(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? static_cast<std::size_t>(st.st_size) : 0;
}

std::string read_file_tail(const std::string& path, std::size_t n) {
    FdGuard guard{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    struct stat st {};
    if (guard.fd < 0 || ::fstat(guard.fd, &st) != 0) {
        throw IoError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    }
    const auto size = static_cast<std::size_t>(st.st_size);
    const std::size_t offset = size > n ? size - n : 0;
    std::string tail(size - offset, '\0');
    std::size_t used = 0;
    while (used < tail.size()) {
        const ssize_t got =
            ::pread(guard.fd, tail.data() + used, tail.size() - used, static_cast<off_t>(offset + used));
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) throw IoError(path, 0, std::string("cannot read file: ") + std::strerror(errno));
        if (got == 0) break;
        used += static_cast<std::size_t>(got);
    }
    tail.resize(used);
    return tail;
}

void check_readable(const std::string& path) {
    FdGuard guard{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
    if (guard.fd < 0) throw IoError(path, 0, std::string("cannot open file: ") + std::strerror(errno));
    struct stat st {};
    if (::fstat(guard.fd, &st) == 0 && S_ISDIR(st.st_mode)) throw IoError(path, 0, "is a directory, not a mesh file");
}

bool is_regular_file(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

Tokenizer::Tokenizer(const std::string& path, std::string_view text, bool hash_comments, long first_line)
    : m_path(path),
      m_begin(text.data()),
      m_pos(text.data()),
      m_end(text.data() + text.size()),
      m_line(first_line),
      m_token_line(first_line),
      m_hash_comments(hash_comments) {}

// The scanning loops work on local copies of the position: stores through
// m_pos could alias the scanned chars and would be repeated every iteration.
bool Tokenizer::skip_space() {
    const char* p = m_pos;
    const char* const end = m_end;
    long line = m_line;
    bool found = false;
    while (p < end) {
        const unsigned char cls = char_class(*p);
        if (cls == 2) {
            ++line;
        } else if (cls == 4 && m_hash_comments) {
            while (p < end && *p != '\n') ++p;
            continue;
        } else if (cls != 1) {
            found = true;
            break;
        }
        ++p;
    }
    m_pos = p;
    m_line = line;
    return found;
}

bool Tokenizer::more_on_line() {
    const char* p = m_pos;
    const char* const end = m_end;
    while (p < end && is_blank(*p)) ++p;
    if (p < end && *p == '#' && m_hash_comments) {
        while (p < end && *p != '\n') ++p;
    }
    m_pos = p;
    return p < end && *p != '\n';
}

void Tokenizer::expect_line_end(const char* what) {
    if (!more_on_line()) return;
    const long line = m_line;
    const std::string_view extra = take_token();
    fail(line, std::string("unexpected extra value ") + quoted(extra) + " after " + what);
}

void Tokenizer::skip_line() {
    while (m_pos < m_end && *m_pos != '\n') ++m_pos;
    if (m_pos < m_end) {
        ++m_pos;
        ++m_line;
    }
}

bool Tokenizer::at_line_start() const { return m_pos == m_begin || m_pos[-1] == '\n'; }

bool Tokenizer::starts_with(std::string_view prefix) const {
    return remaining() >= prefix.size() && std::string_view(m_pos, prefix.size()) == prefix;
}

const char* Tokenizer::take_bytes(std::size_t n, const char* what) {
    if (remaining() < n) fail(m_line, std::string("unexpected end of file while reading ") + what);
    const char* start = m_pos;
    m_line += static_cast<long>(std::count(start, start + n, '\n'));
    m_pos += n;
    m_token_line = m_line;
    return start;
}

std::string_view Tokenizer::take_token() {
    const char* const start = m_pos;
    const char* const end = m_end;
    const unsigned char stop = m_hash_comments ? 1 | 2 | 4 : 1 | 2;
    const char* p = start;
    while (p < end && !(char_class(*p) & stop)) ++p;
    m_pos = p;
    m_token_line = m_line;
    return {start, static_cast<std::size_t>(p - start)};
}

std::string_view Tokenizer::next(const char* what) {
    if (!skip_space()) fail_eof(what);
    return take_token();
}

std::string_view Tokenizer::peek() {
    if (!skip_space()) return {};
    const char* start = m_pos;
    const long line = m_line, token_line = m_token_line;
    const std::string_view token = take_token();
    m_pos = start;
    m_line = line;
    m_token_line = token_line;
    return token;
}

std::string_view Tokenizer::next_on_line(const char* what) {
    if (!more_on_line()) {
        fail(m_line, std::string("line ends before ") + what + (m_pos < m_end ? "" : " (end of file)"));
    }
    return take_token();
}

long Tokenizer::to_long(std::string_view token, const char* what) const {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first < last && *first == '+') ++first;
    // Fast path: up to 18 plain decimal digits cannot overflow a long.
    if (last - first <= 18 && first < last) {
        const bool negative = *first == '-';
        const char* p = first + negative;
        long value = 0;
        while (p < last && static_cast<unsigned>(*p - '0') < 10u) value = 10 * value + (*p++ - '0');
        if (p == last && p > first + negative) return negative ? -value : value;
    }
    long value = 0;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range)
        fail_token(std::string("integer out of range ") + quoted(token) + " for " + what);
    if (ec != std::errc() || ptr != last || first == last) {
        fail_token(std::string("expected an integer for ") + what + ", found " + quoted(token));
    }
    return value;
}

double Tokenizer::to_double(std::string_view token, const char* what) const {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first < last && *first == '+') ++first;
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range && ptr == last && token.size() < 128) {
        // Overflow (-> +-inf) or underflow (-> denormal or 0): let strtod decide.
        const std::string copy(first, last);
        value = std::strtod(copy.c_str(), nullptr);
        return value;
    }
    if (ec != std::errc() || ptr != last || first == last) {
        fail_token(std::string("expected a number for ") + what + ", found " + quoted(token));
    }
    return value;
}

long Tokenizer::next_long(const char* what, bool same_line) {
    return to_long(same_line ? next_on_line(what) : next(what), what);
}

int Tokenizer::next_int(const char* what, bool same_line) {
    const long v = next_long(what, same_line);
    if (v < -2147483647L - 1 || v > 2147483647L) fail_token(std::string("integer out of range for ") + what);
    return static_cast<int>(v);
}

double Tokenizer::next_double(const char* what, bool same_line) {
    return to_double(same_line ? next_on_line(what) : next(what), what);
}

double Tokenizer::next_finite(const char* what, bool same_line) {
    const double v = next_double(what, same_line);
    if (!std::isfinite(v)) fail_token(std::string("non-finite value for ") + what);
    return v;
}

long Tokenizer::next_count(const char* what, int tokens_per_record, bool same_line) {
    const long n = next_long(what, same_line);
    if (n < 0) fail_token(std::string("negative count for ") + what);
    // Each record needs at least tokens_per_record tokens of one character,
    // each followed by a separator (the very last one possibly not).
    // Small counts are let through so that a truncated file is reported where
    // the data actually stop; large ones must fit before anything is allocated.
    constexpr long kSmall = 1L << 16;
    const std::size_t per = 2 * static_cast<std::size_t>(tokens_per_record);
    const std::size_t capacity = (remaining() + 1) / per;
    if (n > kSmall && static_cast<std::size_t>(n) > capacity) {
        fail_token(std::string("declares ") + std::to_string(n) + " " + what +
                   " but the rest of the file can hold at most " + std::to_string(capacity) + " (truncated file?)");
    }
    return n;
}

void Tokenizer::fail(long line, const std::string& message) const { throw IoError(m_path, line, message); }

void Tokenizer::fail_eof(const char* what) const {
    // Report the last line that had content: that is where the data stop.
    fail(m_token_line, std::string("unexpected end of file while reading ") + what);
}

std::string quoted(std::string_view token) {
    constexpr std::size_t kMax = 40;
    std::string s = "'";
    for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
        const unsigned char c = static_cast<unsigned char>(token[i]);
        s += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
    }
    if (token.size() > kMax) s += "...";
    return s + "'";
}

bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        char x = a[i], y = b[i];
        if (x >= 'A' && x <= 'Z') x = static_cast<char>(x - 'A' + 'a');
        if (y >= 'A' && y <= 'Z') y = static_cast<char>(y - 'A' + 'a');
        if (x != y) return false;
    }
    return true;
}

bool to_int_exact(double x, int& out) {
    if (!(x >= -2147483648.0 && x <= 2147483647.0)) return false;
    const int v = static_cast<int>(x);
    if (static_cast<double>(v) != x) return false;
    out = v;
    return true;
}

}  // namespace remesh::io

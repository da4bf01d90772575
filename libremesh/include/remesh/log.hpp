#pragma once
/// @file log.hpp
/// @brief Host-replaceable logging and progress reporting. The library never
/// prints: every message goes through a Logger the host may replace.

#include <remesh/export.hpp>
#include <functional>
#include <string>

namespace remesh {

enum class LogLevel { debug = 0, info = 1, warning = 2, error = 3 };

/// A sink for library messages. The default sink discards everything.
using LogSink = std::function<void(LogLevel, const std::string&)>;

/// Progress callback: (stage name, fraction in [0,1] or negative if unknown,
/// short status line). Return false to ask the library to stop early (the
/// mesh is left valid).
using ProgressCallback = std::function<bool(const std::string& stage, double fraction, const std::string& status)>;

/// A small logger passed by reference to algorithms (no global state).
class REMESH_API Logger {
public:
    Logger() = default;
    explicit Logger(LogSink sink, LogLevel min_level = LogLevel::info)
        : m_sink(std::move(sink)), m_min_level(min_level) {}

    void log(LogLevel level, const std::string& message) const {
        if (m_sink && level >= m_min_level) m_sink(level, message);
    }
    void debug(const std::string& m) const { log(LogLevel::debug, m); }
    void info(const std::string& m) const { log(LogLevel::info, m); }
    void warning(const std::string& m) const { log(LogLevel::warning, m); }
    void error(const std::string& m) const { log(LogLevel::error, m); }
    bool enabled(LogLevel level) const { return m_sink && level >= m_min_level; }

private:
    LogSink m_sink;
    LogLevel m_min_level = LogLevel::info;
};

}  // namespace remesh

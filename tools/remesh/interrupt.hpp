#pragma once
// SIGINT/SIGTERM: the first one sets a flag that long commands check at
// safe points (improve: the library's progress callback, which stops the
// schedule cleanly; deform: between steps), so they end with a message,
// exit 128 + signal and no partial output file. A second signal ends the
// process at once (the default action is restored after the first).
#include <stdexcept>
#include <string>

namespace remesh::cli {

/// Installs the handlers; also ignores SIGXFSZ, so that a write beyond the
/// file-size limit (ulimit -f) fails as an I/O error, cleaned up and
/// reported like a full disk, instead of killing the process mid-write.
void install_signal_handlers();

/// The signal received so far (0 if none).
int interrupt_signal();

/// Thrown at a safe point after a signal; guarded() turns it into one
/// message and exit 128 + signal.
class Interrupted : public std::runtime_error {
public:
    /// @param consequence what the command leaves behind, for the message.
    Interrupted(int signal, const std::string& consequence);
    int signal() const { return m_signal; }

private:
    int m_signal;
};

/// Throws Interrupted if a signal arrived.
void check_interrupted(const std::string& consequence);

}  // namespace remesh::cli

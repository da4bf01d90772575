#include "interrupt.hpp"

#include <csignal>
#include <string>

namespace remesh::cli {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int signal) { g_signal = signal; }

void handle(int signal) {
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    // SA_RESETHAND: a second signal takes the default action (ends the process).
    action.sa_flags = SA_RESETHAND;
    sigaction(signal, &action, nullptr);
}

}  // namespace

void install_signal_handlers() {
    handle(SIGINT);
    handle(SIGTERM);
    std::signal(SIGXFSZ, SIG_IGN);
}

int interrupt_signal() { return g_signal; }

Interrupted::Interrupted(int signal, const std::string& consequence)
    : std::runtime_error(std::string("interrupted by ") +
                         (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal") + "; " + consequence),
      m_signal(signal) {}

void check_interrupted(const std::string& consequence) {
    if (g_signal != 0) throw Interrupted(g_signal, consequence);
}

}  // namespace remesh::cli

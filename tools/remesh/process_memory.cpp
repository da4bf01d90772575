#include "process_memory.hpp"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace remesh::cli {

namespace {

// Sum of the clean (Shared_Clean, Private_Clean) pages in Linux's per-process
// rollup of its mappings, in MiB.
double clean_resident_mib() {
    std::ifstream f("/proc/self/smaps_rollup");
    double kib = 0;
    for (std::string line; std::getline(f, line);) {
        if (line.rfind("Shared_Clean:", 0) != 0 && line.rfind("Private_Clean:", 0) != 0) continue;
        std::istringstream s(line.substr(line.find(':') + 1));
        double v = 0;
        if (s >> v) kib += v;
    }
    return kib / 1024.0;
}

}  // namespace

MemoryProbe::MemoryProbe() : m_clean_at_start_mib(clean_resident_mib()) {}

double MemoryProbe::peak_rss_mib() const {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
}

double MemoryProbe::peak_private_mib() const { return peak_rss_mib() - m_clean_at_start_mib; }

}  // namespace remesh::cli

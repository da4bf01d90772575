#pragma once
// The process's peak memory, for --stats. Two figures:
//  - peak_rss_mib: the peak resident set (getrusage), what `time -v` shows;
//  - peak_private_mib: an upper bound of the peak private memory, the peak
//    resident set minus the clean file-backed pages (shared-library code and
//    read-only data) resident when the probe was made. Those pages are the
//    page cache of the library files: the kernel holds them once per machine
//    however many processes map them, and can drop and re-read them, so they
//    are not memory a process's mesh needs. Clean pages only accumulate
//    (no reclaim on a machine with free memory), hence the bound; code first
//    run after the probe counts as private, which keeps it conservative.
namespace remesh::cli {

class MemoryProbe {
public:
    /// Make it once the libraries are loaded (after MPI_Init for remesh-mpi).
    MemoryProbe();
    double peak_rss_mib() const;
    double peak_private_mib() const;

private:
    double m_clean_at_start_mib = 0;  // 0 where /proc/self/smaps_rollup is missing
};

}  // namespace remesh::cli

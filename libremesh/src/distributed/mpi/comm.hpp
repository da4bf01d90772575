#pragma once
// The driver's use of MPI (internal header): typed all-to-all exchanges of
// plain records, reductions, and the agreement on errors that keeps every
// rank from hanging when one of them fails.
//
// Every step that can fail on one rank (reading, building a part, improving
// it) runs locally inside agree_on_errors(), which is collective: if any
// rank failed, every rank throws the same DistributedError (the lowest
// failing rank's message). Collective exchanges run only between such steps,
// on data every rank has validated, so no rank waits on one that left.
#include <remesh/distributed.hpp>

#include <mpi.h>

#include <cstdint>
#include <algorithm>
#include <cstring>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

namespace remesh::mpi {

struct Comm {
    MPI_Comm comm;
    int rank = 0, size = 1;
    explicit Comm(MPI_Comm c);
};

/// Runs `step` on this rank; collective: rethrows on every rank as
/// DistributedError if it threw on any.
void agree_on_errors(const Comm& c, const std::function<void()>& step);

/// Collective: throws DistributedError on every rank if `problem` is not
/// empty on some rank (the lowest such rank's text).
void agree_on_problem(const Comm& c, const std::string& problem);

long long sum(const Comm& c, long long x);
double sum(const Comm& c, double x);
long long max(const Comm& c, long long x);
double min(const Comm& c, double x);
double max(const Comm& c, double x);
/// Sum of x over the ranks before this one.
long long exclusive_sum(const Comm& c, long long x);
/// x of every rank, by rank.
std::vector<double> all_values(const Comm& c, double x);
std::vector<long long> all_values(const Comm& c, long long x);

/// The all-to-all of flat buffers: send holds, rank by rank, counts[r]
/// bytes for rank r; returns what arrived (rank by rank) and its counts.
/// Adds the bytes sent to *bytes. At most 2 GiB in and out per rank.
std::vector<char> exchange_flat(const Comm& c, std::vector<char>&& send, const std::vector<int>& counts,
                                std::vector<int>& received, double* bytes);

/// Sends send[r] to rank r and returns what each rank sent here, by source
/// rank. `send` is consumed rank by rank as it is packed (one copy of the
/// data in flight at a time on each side, not three).
template <class T>
std::vector<std::vector<T>> exchange(const Comm& c, std::vector<std::vector<T>>&& send, double* bytes) {
    static_assert(std::is_trivially_copyable_v<T>, "exchanged records are plain data");
    std::vector<int> counts(send.size());
    std::size_t total = 0;
    for (std::size_t r = 0; r < send.size(); ++r) total += send[r].size() * sizeof(T);
    std::vector<char> flat(total);
    std::size_t at = 0;
    for (std::size_t r = 0; r < send.size(); ++r) {
        const std::size_t n = send[r].size() * sizeof(T);
        counts[r] = static_cast<int>(std::min<std::size_t>(n, 0x7fffffff));
        if (n) std::memcpy(flat.data() + at, send[r].data(), n);
        at += n;
        std::vector<T>().swap(send[r]);
    }
    std::vector<int> received;
    const std::vector<char> got = exchange_flat(c, std::move(flat), counts, received, bytes);
    std::vector<std::vector<T>> out(received.size());
    at = 0;
    for (std::size_t r = 0; r < received.size(); ++r) {
        out[r].resize(static_cast<std::size_t>(received[r]) / sizeof(T));
        if (received[r]) std::memcpy(out[r].data(), got.data() + at, static_cast<std::size_t>(received[r]));
        at += static_cast<std::size_t>(received[r]);
    }
    return out;
}

template <class T>
std::vector<std::vector<T>> exchange(const Comm& c, const std::vector<std::vector<T>>& send, double* bytes) {
    return exchange(c, std::vector<std::vector<T>>(send), bytes);
}

/// Rank that owns a key in the rendezvous exchanges (faces, vertices):
/// a fixed hash, so the same for every run.
int home_rank(std::uint64_t a, std::uint64_t b, std::uint64_t c, int size);

}  // namespace remesh::mpi

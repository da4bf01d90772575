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
/// bytes for rank r; what arrives goes, rank by rank, into the buffer that
/// receive_buffer(total bytes) returns, and its counts into `received`.
/// Adds the bytes sent to *bytes. At most 2 GiB in and out per rank.
void exchange_flat(const Comm& c, std::vector<char>&& send, const std::vector<int>& counts,
                   const std::function<char*(std::size_t)>& receive_buffer, std::vector<int>& received, double* bytes);

/// What exchange() received: every source rank's records in one array, by
/// rank (`got[r]`, or iterate over the ranks).
template <class T>
class Received {
public:
    struct Slice {
        const T* first;
        const T* last;
        const T* begin() const { return first; }
        const T* end() const { return last; }
        std::size_t size() const { return static_cast<std::size_t>(last - first); }
        bool empty() const { return first == last; }
        const T& operator[](std::size_t i) const { return first[i]; }
    };
    class Iterator {
    public:
        Iterator(const Received* r, std::size_t rank) : m_r(r), m_rank(rank) {}
        Slice operator*() const { return (*m_r)[m_rank]; }
        Iterator& operator++() {
            ++m_rank;
            return *this;
        }
        bool operator!=(const Iterator& o) const { return m_rank != o.m_rank; }

    private:
        const Received* m_r;
        std::size_t m_rank;
    };

    Slice operator[](std::size_t rank) const {
        return {m_data.data() + m_begin[rank], m_data.data() + m_begin[rank + 1]};
    }
    std::size_t size() const { return m_begin.size() - 1; }
    Iterator begin() const { return Iterator(this, 0); }
    Iterator end() const { return Iterator(this, size()); }
    std::size_t records() const { return m_data.size(); }

    std::vector<T> m_data;
    std::vector<std::size_t> m_begin{0};  // m_data index of each rank's first record, then the end
};

/// Sends send[r] to rank r and returns what each rank sent here, by source
/// rank. `send` is consumed rank by rank as it is packed, and the records
/// arrive in place: one copy of the data in flight at a time on each side.
template <class T>
Received<T> exchange(const Comm& c, std::vector<std::vector<T>>&& send, double* bytes) {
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
    Received<T> out;
    std::vector<int> received;
    exchange_flat(c, std::move(flat), counts, [&](std::size_t bytes_in) {
        out.m_data.resize(bytes_in / sizeof(T));
        return reinterpret_cast<char*>(out.m_data.data());
    }, received, bytes);
    std::size_t first = 0;
    out.m_begin.clear();
    out.m_begin.push_back(0);
    for (int n : received) {
        first += static_cast<std::size_t>(n) / sizeof(T);
        out.m_begin.push_back(first);
    }
    return out;
}

template <class T>
Received<T> exchange(const Comm& c, const std::vector<std::vector<T>>& send, double* bytes) {
    return exchange(c, std::vector<std::vector<T>>(send), bytes);
}

/// Rank that owns a key in the rendezvous exchanges (faces, vertices):
/// a fixed hash, so the same for every run.
int home_rank(std::uint64_t a, std::uint64_t b, std::uint64_t c, int size);

}  // namespace remesh::mpi

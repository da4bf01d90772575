#pragma once
// Deterministic parallel building blocks for whole-mesh loops: results
// independent of the thread count.
//
// Each helper gives the same result for any thread count:
// - for_chunks splits [0, n) into chunks of a fixed size (never derived from
//   the thread count), so per-chunk partial results merged in chunk order are
//   the same however the chunks were scheduled;
// - first_index returns the smallest index satisfying a predicate, i.e. what
//   a serial scan would find first (error messages name the same element);
// - sort requires a strict total order (no two elements compare equivalent):
//   a sorted sequence is then unique, so chunked sorting plus merging equals
//   std::sort.
// Callers pass the resolved thread count (resolve_threads in parallel.hpp);
// the helpers use num_threads clauses and never omp_set_num_threads.
#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>
#include <vector>

namespace remesh::par {

/// Chunk size of whole-mesh loops: large enough to amortize scheduling,
/// small enough for load balance on 10^5-element meshes.
constexpr long kChunk = 8192;

/// Fewer chunks than this run on the calling thread alone: below ~32k
/// elements a loop takes about a millisecond, and waking a second thread
/// (which then spin-waits in the OpenMP runtime after the region) costs more
/// CPU than it saves; profiles of the static schedule on cube10k (15.8k tets)
/// showed 3.6 % of all cycles spinning in libgomp before this threshold.
constexpr long kMinParallelChunks = 4;

inline long chunk_count(long n, long chunk = kChunk) { return n <= 0 ? 0 : (n + chunk - 1) / chunk; }

/// Calls body(begin, end, chunk_index) for every chunk [begin, end) of
/// [0, n), chunks of `chunk` elements, on up to `threads` threads. Runs
/// serially with one thread or fewer than kMinParallelChunks chunks.
template <class Body>
void for_chunks(long n, int threads, Body&& body, long chunk = kChunk) {
    // Bodies must not throw (an exception cannot leave a parallel region):
    // they record failures, and the caller throws after the loop.
    const long nchunks = chunk_count(n, chunk);
    const int nt = threads < 1 ? 1 : threads;
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) if (nt > 1 && nchunks >= kMinParallelChunks)
#endif
    for (long c = 0; c < nchunks; ++c) body(c * chunk, std::min(n, (c + 1) * chunk), c);
    (void)nt;
}

/// Smallest i in [0, n) with pred(i), or n if there is none (the element a
/// serial scan would report first).
template <class Pred>
long first_index(long n, int threads, Pred&& pred) {
    const long nchunks = chunk_count(n);
    std::vector<long> first(static_cast<std::size_t>(nchunks), n);
    for_chunks(n, threads, [&](long begin, long end, long c) {
        for (long i = begin; i < end; ++i)
            if (pred(i)) {
                first[static_cast<std::size_t>(c)] = i;
                break;
            }
    });
    for (long f : first)
        if (f < n) return f;
    return n;
}

/// Sorts v by cmp, which must be a strict total order on the elements
/// present (ties broken by a unique field), so that the result is the unique
/// sorted permutation whatever the thread count: the pieces are sorted in
/// parallel, then merged pairwise.
template <class T, class Cmp>
void sort(std::vector<T>& v, Cmp cmp, int threads) {
    const long n = static_cast<long>(v.size());
    if (threads <= 1 || n < kMinParallelChunks * kChunk) {
        std::sort(v.begin(), v.end(), cmp);
        return;
    }
    const long pieces = threads;
    std::vector<long> bounds(static_cast<std::size_t>(pieces + 1));
    for (long p = 0; p <= pieces; ++p) bounds[static_cast<std::size_t>(p)] = n * p / pieces;
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads)
#endif
    for (long p = 0; p < pieces; ++p)
        std::sort(v.begin() + bounds[static_cast<std::size_t>(p)], v.begin() + bounds[static_cast<std::size_t>(p + 1)], cmp);
    // Pairwise merge rounds: width 1, 2, 4, ... pieces.
    for (long width = 1; width < pieces; width *= 2) {
        const long pairs = (pieces + 2 * width - 1) / (2 * width);
#ifdef _OPENMP
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (pairs > 1)
#endif
        for (long k = 0; k < pairs; ++k) {
            const long lo = k * 2 * width, mid = std::min(pieces, lo + width), hi = std::min(pieces, lo + 2 * width);
            if (mid >= hi) continue;
            std::inplace_merge(v.begin() + bounds[static_cast<std::size_t>(lo)],
                               v.begin() + bounds[static_cast<std::size_t>(mid)],
                               v.begin() + bounds[static_cast<std::size_t>(hi)], cmp);
        }
    }
}

}  // namespace remesh::par

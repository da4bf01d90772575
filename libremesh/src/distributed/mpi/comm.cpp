// MPI helpers of the distributed driver.
#include "distributed/mpi/comm.hpp"

#include <climits>
#include <stdexcept>

namespace remesh::mpi {

Comm::Comm(MPI_Comm c) : comm(c) {
    MPI_Comm_rank(c, &rank);
    MPI_Comm_size(c, &size);
}

void agree_on_problem(const Comm& c, const std::string& problem) {
    int mine = problem.empty() ? c.size : c.rank, first = c.size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c.comm);
    if (first == c.size) return;
    int length = first == c.rank ? static_cast<int>(problem.size()) : 0;
    MPI_Bcast(&length, 1, MPI_INT, first, c.comm);
    std::string text = first == c.rank ? problem : std::string(static_cast<std::size_t>(length), ' ');
    MPI_Bcast(text.data(), length, MPI_CHAR, first, c.comm);
    throw DistributedError(first, text);
}

void agree_on_errors(const Comm& c, const std::function<void()>& step) {
    std::string problem;
    try {
        step();
    } catch (const DistributedError& e) {
        problem = e.message();
    } catch (const std::bad_alloc&) {
        problem = "out of memory";
    } catch (const std::exception& e) {
        problem = e.what();
        if (problem.empty()) problem = "unknown error";
    }
    agree_on_problem(c, problem);
}

namespace {
template <class T>
T reduce(const Comm& c, T x, MPI_Datatype type, MPI_Op op) {
    T out{};
    MPI_Allreduce(&x, &out, 1, type, op, c.comm);
    return out;
}
}  // namespace

long long sum(const Comm& c, long long x) { return reduce(c, x, MPI_LONG_LONG, MPI_SUM); }
double sum(const Comm& c, double x) { return reduce(c, x, MPI_DOUBLE, MPI_SUM); }
long long max(const Comm& c, long long x) { return reduce(c, x, MPI_LONG_LONG, MPI_MAX); }
double min(const Comm& c, double x) { return reduce(c, x, MPI_DOUBLE, MPI_MIN); }
double max(const Comm& c, double x) { return reduce(c, x, MPI_DOUBLE, MPI_MAX); }

long long exclusive_sum(const Comm& c, long long x) {
    long long out = 0;
    MPI_Exscan(&x, &out, 1, MPI_LONG_LONG, MPI_SUM, c.comm);
    return c.rank == 0 ? 0 : out;  // MPI leaves rank 0's result undefined
}

std::vector<double> all_values(const Comm& c, double x) {
    std::vector<double> out(static_cast<std::size_t>(c.size));
    MPI_Allgather(&x, 1, MPI_DOUBLE, out.data(), 1, MPI_DOUBLE, c.comm);
    return out;
}

std::vector<long long> all_values(const Comm& c, long long x) {
    std::vector<long long> out(static_cast<std::size_t>(c.size));
    MPI_Allgather(&x, 1, MPI_LONG_LONG, out.data(), 1, MPI_LONG_LONG, c.comm);
    return out;
}

void exchange_flat(const Comm& c, std::vector<char>&& send, const std::vector<int>& counts,
                   const std::function<char*(std::size_t)>& receive_buffer, std::vector<int>& received, double* bytes) {
    const auto n = static_cast<std::size_t>(c.size);
    std::vector<int> send_displs(n), recv_displs(n);
    received.assign(n, 0);
    // MPI counts are ints: one exchange moves at most 2 GiB per rank
    // (docs/distributed.md, limits). Agreed on before any rank sends.
    agree_on_problem(c, send.size() > INT_MAX ? "more than 2 GiB to send in one exchange" : "");
    long long total_recv = 0;
    int at = 0;
    for (std::size_t r = 0; r < n; ++r) {
        send_displs[r] = at;
        at += counts[r];
    }
    MPI_Alltoall(counts.data(), 1, MPI_INT, received.data(), 1, MPI_INT, c.comm);
    for (std::size_t r = 0; r < n; ++r) {
        recv_displs[r] = static_cast<int>(std::min<long long>(total_recv, INT_MAX));
        total_recv += received[r];
    }
    agree_on_problem(c, total_recv > INT_MAX ? "more than 2 GiB to receive in one exchange" : "");
    char* recv = receive_buffer(static_cast<std::size_t>(total_recv));
    MPI_Alltoallv(send.data(), counts.data(), send_displs.data(), MPI_BYTE, recv, received.data(),
                  recv_displs.data(), MPI_BYTE, c.comm);
    if (bytes) *bytes += static_cast<double>(send.size());
    std::vector<char>().swap(send);
}

int home_rank(std::uint64_t a, std::uint64_t b, std::uint64_t c, int size) {
    auto mix = [](std::uint64_t x) {  // splitmix64's finalizer
        x += 0x9e3779b97f4a7c15ULL;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        return x ^ (x >> 31);
    };
    return static_cast<int>(mix(a ^ mix(b ^ mix(c))) % static_cast<std::uint64_t>(size));
}

}  // namespace remesh::mpi

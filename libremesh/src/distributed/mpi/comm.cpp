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

std::vector<std::vector<char>> exchange_bytes(const Comm& c, const std::vector<std::vector<char>>& send, double* bytes) {
    const auto n = static_cast<std::size_t>(c.size);
    std::vector<int> send_counts(n), recv_counts(n), send_displs(n), recv_displs(n);
    long long total_send = 0, total_recv = 0;
    for (std::size_t r = 0; r < n; ++r) {
        send_counts[r] = static_cast<int>(send[r].size());
        send_displs[r] = static_cast<int>(total_send);
        total_send += static_cast<long long>(send[r].size());
    }
    // MPI counts are ints: one exchange moves at most 2 GiB per rank
    // (docs/distributed.md, limits). Agreed on before any rank sends.
    agree_on_problem(c, total_send > INT_MAX ? "more than 2 GiB to send in one exchange" : "");
    MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, c.comm);
    for (std::size_t r = 0; r < n; ++r) {
        recv_displs[r] = static_cast<int>(total_recv);
        total_recv += recv_counts[r];
    }
    agree_on_problem(c, total_recv > INT_MAX ? "more than 2 GiB to receive in one exchange" : "");
    std::vector<char> flat_send(static_cast<std::size_t>(total_send)), flat_recv(static_cast<std::size_t>(total_recv));
    for (std::size_t r = 0; r < n; ++r)
        if (!send[r].empty()) std::memcpy(flat_send.data() + send_displs[r], send[r].data(), send[r].size());
    MPI_Alltoallv(flat_send.data(), send_counts.data(), send_displs.data(), MPI_BYTE, flat_recv.data(),
                  recv_counts.data(), recv_displs.data(), MPI_BYTE, c.comm);
    if (bytes) *bytes += static_cast<double>(total_send);
    std::vector<std::vector<char>> out(n);
    for (std::size_t r = 0; r < n; ++r)
        out[r].assign(flat_recv.begin() + recv_displs[r], flat_recv.begin() + recv_displs[r] + recv_counts[r]);
    return out;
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

// The MPI collectives of the decomposed run (core/parallel/, private):
// vectors of plain-data records sent as bytes, and the reductions of one
// value that every rank needs.
#pragma once

#include <mpi.h>

#include <cstdint>
#include <vector>

namespace caldem::decomposed_detail {

// What this rank handed to MPI for the others and how long it spent in MPI
// calls, waiting for the others included (the figures of `caldem bench`
// under mpirun). A reduction counts its buffer once, a gather to every rank
// its part once per other rank.
struct Traffic {
  int64_t bytes = 0, calls = 0;
  double seconds = 0.0;
};
inline Traffic traffic_of_rank;

// Counts one call of `bytes` payload and its time, from here to the end of the scope.
class Counted {
 public:
  explicit Counted(int64_t bytes) : start_(MPI_Wtime()) {
    traffic_of_rank.bytes += bytes;
    ++traffic_of_rank.calls;
  }
  ~Counted() { traffic_of_rank.seconds += MPI_Wtime() - start_; }
  Counted(const Counted&) = delete;
  Counted& operator=(const Counted&) = delete;

 private:
  double start_;
};

// out[s] to rank s, for every s; what every rank sent to this one, in rank order.
template <class T>
std::vector<T> all_to_all(const std::vector<std::vector<T>>& out, MPI_Comm comm) {
  const int P = static_cast<int>(out.size());
  int me = 0;
  MPI_Comm_rank(comm, &me);
  std::vector<int> send_bytes(P), recv_bytes(P), send_at(P), recv_at(P);
  int64_t to_others = 0;
  for (int s = 0; s < P; ++s) {
    send_bytes[s] = static_cast<int>(out[s].size() * sizeof(T));
    if (s != me) to_others += send_bytes[s];
  }
  const Counted counted(to_others + P * int64_t{sizeof(int)});
  MPI_Alltoall(send_bytes.data(), 1, MPI_INT, recv_bytes.data(), 1, MPI_INT, comm);
  std::vector<char> send;
  for (int s = 0; s < P; ++s) {
    send_at[s] = static_cast<int>(send.size());
    const char* b = reinterpret_cast<const char*>(out[s].data());
    send.insert(send.end(), b, b + send_bytes[s]);
  }
  int total = 0;
  for (int s = 0; s < P; ++s) recv_at[s] = total, total += recv_bytes[s];
  std::vector<T> in(static_cast<size_t>(total) / sizeof(T));
  MPI_Alltoallv(send.data(), send_bytes.data(), send_at.data(), MPI_BYTE, in.data(), recv_bytes.data(), recv_at.data(),
                MPI_BYTE, comm);
  return in;
}

// Every rank's `mine`, concatenated in rank order, on every rank (root < 0) or on root.
template <class T>
std::vector<T> gather(const std::vector<T>& mine, MPI_Comm comm, int root = -1) {
  int P = 1, me = 0;
  MPI_Comm_size(comm, &P);
  MPI_Comm_rank(comm, &me);
  const int bytes = static_cast<int>(mine.size() * sizeof(T));
  const Counted counted((root < 0 ? P - 1 : (me == root ? 0 : 1)) * int64_t{bytes} + int64_t{sizeof(int)});
  std::vector<int> counts(P), at(P);
  MPI_Allgather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int s = 0; s < P; ++s) at[s] = total, total += counts[s];
  std::vector<T> all(root < 0 || root == me ? static_cast<size_t>(total) / sizeof(T) : 0);
  if (root < 0) MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, comm);
  else MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), counts.data(), at.data(), MPI_BYTE, root, comm);
  return all;
}

inline double all_max(double v, MPI_Comm comm) {
  const Counted counted(sizeof v);
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, comm);
  return v;
}
inline double all_min(double v, MPI_Comm comm) {
  const Counted counted(sizeof v);
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MIN, comm);
  return v;
}

}  // namespace caldem::decomposed_detail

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

// The buffers of the collectives below, kept by a caller across steps so
// that a call in the step loop allocates nothing once they have grown.
struct CollectiveScratch {
  std::vector<int> send_bytes, recv_bytes, send_at, recv_at;
  std::vector<char> send;
};

// out[s] to rank s, for every s; in: what every rank sent to this one, in rank order.
template <class T>
void all_to_all(const std::vector<std::vector<T>>& out, std::vector<T>& in, CollectiveScratch& s, MPI_Comm comm) {
  const int P = static_cast<int>(out.size());
  int me = 0;
  MPI_Comm_rank(comm, &me);
  s.send_bytes.resize(P), s.recv_bytes.resize(P), s.send_at.resize(P), s.recv_at.resize(P);
  int64_t to_others = 0;
  for (int r = 0; r < P; ++r) {
    s.send_bytes[r] = static_cast<int>(out[r].size() * sizeof(T));
    if (r != me) to_others += s.send_bytes[r];
  }
  const Counted counted(to_others + P * int64_t{sizeof(int)});
  MPI_Alltoall(s.send_bytes.data(), 1, MPI_INT, s.recv_bytes.data(), 1, MPI_INT, comm);
  s.send.clear();
  for (int r = 0; r < P; ++r) {
    s.send_at[r] = static_cast<int>(s.send.size());
    const char* b = reinterpret_cast<const char*>(out[r].data());
    s.send.insert(s.send.end(), b, b + s.send_bytes[r]);
  }
  int total = 0;
  for (int r = 0; r < P; ++r) s.recv_at[r] = total, total += s.recv_bytes[r];
  in.resize(static_cast<size_t>(total) / sizeof(T));
  MPI_Alltoallv(s.send.data(), s.send_bytes.data(), s.send_at.data(), MPI_BYTE, in.data(), s.recv_bytes.data(),
                s.recv_at.data(), MPI_BYTE, comm);
}
template <class T>
std::vector<T> all_to_all(const std::vector<std::vector<T>>& out, MPI_Comm comm) {
  CollectiveScratch s;
  std::vector<T> in;
  all_to_all(out, in, s, comm);
  return in;
}

// all: every rank's `mine`, concatenated in rank order, on every rank (root
// < 0) or on root; rank r's part begins at byte s.recv_at[r].
template <class T>
void gather(const std::vector<T>& mine, std::vector<T>& all, CollectiveScratch& s, MPI_Comm comm, int root = -1) {
  int P = 1, me = 0;
  MPI_Comm_size(comm, &P);
  MPI_Comm_rank(comm, &me);
  const int bytes = static_cast<int>(mine.size() * sizeof(T));
  const Counted counted((root < 0 ? P - 1 : (me == root ? 0 : 1)) * int64_t{bytes} + int64_t{sizeof(int)});
  s.recv_bytes.resize(P), s.recv_at.resize(P);
  MPI_Allgather(&bytes, 1, MPI_INT, s.recv_bytes.data(), 1, MPI_INT, comm);
  int total = 0;
  for (int r = 0; r < P; ++r) s.recv_at[r] = total, total += s.recv_bytes[r];
  all.resize(root < 0 || root == me ? static_cast<size_t>(total) / sizeof(T) : 0);
  if (root < 0)
    MPI_Allgatherv(mine.data(), bytes, MPI_BYTE, all.data(), s.recv_bytes.data(), s.recv_at.data(), MPI_BYTE, comm);
  else
    MPI_Gatherv(mine.data(), bytes, MPI_BYTE, all.data(), s.recv_bytes.data(), s.recv_at.data(), MPI_BYTE, root, comm);
}
template <class T>
std::vector<T> gather(const std::vector<T>& mine, MPI_Comm comm, int root = -1) {
  CollectiveScratch s;
  std::vector<T> all;
  gather(mine, all, s, comm, root);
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

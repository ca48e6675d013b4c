// The MPI collectives of the decomposed run (core/parallel/, private):
// vectors of plain-data records sent as bytes, and the reductions of one
// value that every rank needs.
#pragma once

#include <mpi.h>

#include <vector>

namespace caldem::decomposed_detail {

// out[s] to rank s, for every s; what every rank sent to this one, in rank order.
template <class T>
std::vector<T> all_to_all(const std::vector<std::vector<T>>& out, MPI_Comm comm) {
  const int P = static_cast<int>(out.size());
  std::vector<int> send_bytes(P), recv_bytes(P), send_at(P), recv_at(P);
  for (int s = 0; s < P; ++s) send_bytes[s] = static_cast<int>(out[s].size() * sizeof(T));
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
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, comm);
  return v;
}
inline double all_min(double v, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MIN, comm);
  return v;
}

}  // namespace caldem::decomposed_detail

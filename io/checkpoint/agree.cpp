// Cross-rank agreement on errors during a checkpoint write or read: the lowest failing
// rank's message is broadcast so that every rank throws the same error at the same point
// (a rank that threw alone would leave the others waiting in a collective HDF5 call).
#include <stdexcept>

#include "io/checkpoint/internal.hpp"

namespace rockdem::ckpt {

void agree(const Comm& c, const std::string& err, bool reading) {
  int mine = err.empty() ? c.size : c.rank, first = c.size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c.comm);
  if (first == c.size) return;
  std::string msg = err;
  int len = c.rank == first ? static_cast<int>(msg.size()) : 0;
  MPI_Bcast(&len, 1, MPI_INT, first, c.comm);
  msg.resize(static_cast<std::size_t>(len));
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, c.comm);
  if (reading) throw CheckpointError(msg);
  throw std::runtime_error(msg);
}

}  // namespace rockdem::ckpt

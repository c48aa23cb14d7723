#pragma once
// Thin MPI helpers: the communicator plus the handful of reductions the engine and
// scenarios need. Only parallel/, io/ and scenarios/ include this (core/ never does).
#include <mpi.h>

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace rockdem {

struct Comm {
  MPI_Comm comm = MPI_COMM_WORLD;
  int rank = 0;
  int size = 1;

  static Comm world() {
    Comm c;
    c.comm = MPI_COMM_WORLD;
    MPI_Comm_rank(c.comm, &c.rank);
    MPI_Comm_size(c.comm, &c.size);
    return c;
  }
  bool root() const { return rank == 0; }

  double sum(double v) const { return reduce(v, MPI_SUM); }
  double max(double v) const { return reduce(v, MPI_MAX); }
  double min(double v) const { return reduce(v, MPI_MIN); }
  long sum(long v) const {
    long out = 0;
    MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_SUM, comm);
    return out;
  }
  long max(long v) const {
    long out = 0;
    MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_MAX, comm);
    return out;
  }
  bool any(bool v) const {
    int in = v ? 1 : 0, out = 0;
    MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm);
    return out != 0;
  }
  void sum_in_place(std::span<double> v) const {
    if (!v.empty()) MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_SUM, comm);
  }
  void max_in_place(std::span<double> v) const {
    if (!v.empty()) MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, MPI_MAX, comm);
  }
  // Exclusive prefix sum of a count (offset of this rank's block in a global array).
  long exscan(long v) const {
    long out = 0;
    MPI_Exscan(&v, &out, 1, MPI_LONG, MPI_SUM, comm);
    return rank == 0 ? 0 : out;
  }
  void barrier() const { MPI_Barrier(comm); }

 private:
  double reduce(double v, MPI_Op op) const {
    double out = 0.0;
    MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, op, comm);
    return out;
  }
};

// Gather variable-length double buffers on rank 0 (concatenated in rank order); other
// ranks get an empty vector. For logs and small outputs.
std::vector<double> gather_to_root(const Comm& c, const std::vector<double>& mine);

// Exchange variable-length double buffers with every rank (counts by MPI_Alltoall, data by
// MPI_Alltoallv). Used on rebuild steps only (migration); per-step traffic uses HaloPlan.
std::vector<double> alltoallv(const Comm& c, const std::vector<std::vector<double>>& send,
                              std::vector<int>* recv_counts = nullptr);

}  // namespace rockdem

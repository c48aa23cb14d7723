#pragma once
// Rank-count comparisons inside one mpiexec: the first k world ranks form a communicator
// of size k (the others get none, `active` false), so a test can run the same case on 1
// rank and on all ranks and compare.
#include "parallel/comm.hpp"

namespace rockdem_test {

struct SubComm {
  rockdem::Comm comm;
  bool active = false;
  explicit SubComm(int k) {
    const rockdem::Comm w = rockdem::Comm::world();
    MPI_Comm c;
    MPI_Comm_split(w.comm, w.rank < k ? 0 : MPI_UNDEFINED, w.rank, &c);
    active = c != MPI_COMM_NULL;
    if (active) {
      comm.comm = c;
      MPI_Comm_rank(c, &comm.rank);
      MPI_Comm_size(c, &comm.size);
    }
  }
  ~SubComm() {
    if (active) MPI_Comm_free(&comm.comm);
  }
  SubComm(const SubComm&) = delete;
  SubComm& operator=(const SubComm&) = delete;
};

}  // namespace rockdem_test

#pragma once
// Rank-count comparisons inside one mpiexec: the first k world ranks form a communicator
// of size k (the others get none, `active` false), so a test can run the same case on 1
// rank and on all ranks and compare.
#include <map>
#include <utility>
#include <vector>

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

// The rank counts a comparison runs on inside one mpiexec: 1, 2 (when the world has more than
// 2 ranks) and all of them.
inline std::vector<int> comparison_rank_counts() {
  const rockdem::Comm w = rockdem::Comm::world();
  std::vector<int> ranks = {1};
  if (w.size > 2) ranks.push_back(2);
  if (w.size > 1) ranks.push_back(w.size);
  return ranks;
}

// f(comm) on the first k world ranks for each k of comparison_rank_counts(); the results by k,
// complete on world rank 0 (a member of every sub-communicator), partial elsewhere.
template <class F>
auto on_each_rank_count(F&& f) {
  std::map<int, decltype(f(std::declval<const rockdem::Comm&>()))> out;
  for (int k : comparison_rank_counts()) {
    SubComm sc(k);
    if (sc.active) out[k] = f(sc.comm);
  }
  return out;
}

}  // namespace rockdem_test

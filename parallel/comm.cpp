#include "parallel/comm.hpp"

#include <numeric>

namespace rockdem {

std::vector<double> gather_to_root(const Comm& c, const std::vector<double>& mine) {
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(c.size), displs(c.size);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, c.comm);
  std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
  std::vector<double> all(c.root() ? static_cast<std::size_t>(displs.back() + counts.back()) : 0);
  MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0, c.comm);
  return all;
}

std::vector<double> alltoallv(const Comm& c, const std::vector<std::vector<double>>& send,
                              std::vector<int>* recv_counts) {
  std::vector<int> scount(c.size), rcount(c.size), sdispl(c.size), rdispl(c.size);
  for (int r = 0; r < c.size; ++r) scount[r] = static_cast<int>(send[r].size());
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, c.comm);
  std::exclusive_scan(scount.begin(), scount.end(), sdispl.begin(), 0);
  std::exclusive_scan(rcount.begin(), rcount.end(), rdispl.begin(), 0);
  std::vector<double> sbuf(static_cast<std::size_t>(sdispl.back() + scount.back()));
  for (int r = 0; r < c.size; ++r) std::copy(send[r].begin(), send[r].end(), sbuf.begin() + sdispl[r]);
  std::vector<double> rbuf(static_cast<std::size_t>(rdispl.back() + rcount.back()));
  MPI_Alltoallv(sbuf.data(), scount.data(), sdispl.data(), MPI_DOUBLE, rbuf.data(), rcount.data(), rdispl.data(),
                MPI_DOUBLE, c.comm);
  if (recv_counts) *recv_counts = rcount;
  return rbuf;
}

}  // namespace rockdem

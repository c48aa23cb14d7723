#include "parallel/rank_agreement.hpp"

#include <fmt/format.h>

namespace rockdem {

std::string agreed_error(const Comm& c, const std::string& local_error) {
  const bool failed = !local_error.empty();
  // The success path costs this one allreduce; the rest runs only when a rank failed.
  int mine = failed ? c.rank : c.size, first = c.size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, c.comm);
  if (first == c.size) return {};
  int one = failed ? 1 : 0, failures = 0;
  MPI_Allreduce(&one, &failures, 1, MPI_INT, MPI_SUM, c.comm);
  std::string msg = c.rank == first ? local_error : std::string();
  int len = static_cast<int>(msg.size());
  MPI_Bcast(&len, 1, MPI_INT, first, c.comm);
  msg.resize(static_cast<std::size_t>(len));
  MPI_Bcast(msg.data(), len, MPI_CHAR, first, c.comm);
  if (c.size == 1) return msg;
  if (failures == 1) return fmt::format("{} (on rank {})", msg, first);
  return fmt::format("{} (on rank {} and {} other rank{})", msg, first, failures - 1, failures == 2 ? "" : "s");
}

}  // namespace rockdem

#include "io/checksum.hpp"

#include <zlib.h>

#include <algorithm>
#include <vector>

namespace rockdem {

std::uint32_t crc32_bytes(std::uint32_t crc, const void* data, std::size_t n) {
  // zlib takes uInt lengths: feed very large blocks in 1 GiB pieces.
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (n > 0) {
    const std::size_t k = std::min<std::size_t>(n, std::size_t{1} << 30);
    c = crc32(c, p, static_cast<uInt>(k));
    p += k;
    n -= k;
  }
  return static_cast<std::uint32_t>(c);
}

std::uint32_t crc32_join(std::uint32_t crc_a, std::uint32_t crc_b, std::uint64_t len_b) {
  return static_cast<std::uint32_t>(crc32_combine64(crc_a, crc_b, static_cast<z_off64_t>(len_b)));
}

std::uint32_t crc32_across_ranks(const Comm& comm, std::uint32_t local_crc, std::uint64_t local_len) {
  if (comm.size == 1) return local_crc;
  const std::uint64_t mine[2] = {local_crc, local_len};
  std::vector<std::uint64_t> all(2 * static_cast<std::size_t>(comm.size));
  MPI_Allgather(mine, 2, MPI_UINT64_T, all.data(), 2, MPI_UINT64_T, comm.comm);
  std::uint32_t crc = 0;
  for (int r = 0; r < comm.size; ++r) crc = crc32_join(crc, static_cast<std::uint32_t>(all[2 * r]), all[2 * r + 1]);
  return crc;
}

}  // namespace rockdem

#pragma once
// Parallel-HDF5 columns: one dataset of N global rows of k components (shape N, or N x k),
// written collectively, each rank writing its own contiguous block of rows as one hyperslab
// at the exclusive prefix sum of the ranks' row counts. Snapshots and checkpoints write their
// per-particle arrays through it; checkpoints also attach to every dataset a uint32 attribute
// `crc32`, the CRC-32 of its bytes as stored, rows in order, combined over the ranks' blocks
// (io/checksum.hpp), so the value does not depend on the rank count. Included by io/*.cpp
// only, like io/h5_util.hpp.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "io/checksum.hpp"
#include "io/h5_util.hpp"
#include "parallel/comm.hpp"

namespace rockdem::h5 {

// This rank's rows [offset, offset + count) of a global array of `total` rows.
struct Block {
  hsize_t offset = 0, count = 0, total = 0;
};

// Collective: the blocks of `n` rows per rank, tiled in rank order.
Block block_of(const Comm& c, std::size_t n);
// `n` rows that every rank holds and rank 0 alone writes (walls, clock, ...).
inline Block root_block(const Comm& c, std::size_t n) { return {0, c.root() ? n : 0, n}; }

struct ColumnOptions {
  bool crc32 = false;    // rows() attaches the crc32 attribute
  bool no_fill = false;  // skip HDF5's fill-value pass: every byte is written anyway
};

class ColumnWriter {
 public:
  // Datasets in the open file `file` (created for MPI-IO on c's ranks), written with
  // collective transfers. Failures throw std::runtime_error naming `context` ("snapshot
  // PATH"), the dataset and HDF5's cause.
  ColumnWriter(const Comm& c, hid_t file, std::string context, ColumnOptions opt = {});

  // Collective: dataset `name` of b.total rows of `comps` elements of T (shape N, or N x
  // comps), this rank's rows [b.offset, b.offset + b.count) from `data`.
  template <class T>
  void rows(const std::string& name, int comps, const T* data, const Block& b) {
    std::optional<std::uint32_t> crc;
    if (opt_.crc32) {
      const std::uint64_t bytes = b.count * static_cast<hsize_t>(comps) * sizeof(T);
      crc = crc32_across_ranks(c_, crc32_bytes(0, data, bytes), bytes);
    }
    write(name, types<T>(), comps, b, data, crc, false);
  }

  // Collective, any element type: `types` = (memory, file); `scalar`: a scalar dataspace
  // (one element, b.total = 1); `crc`: the crc32 attribute's value, the same on every rank.
  // A rank with no rows still joins: collective MPI-IO needs every rank.
  void write(const std::string& name, std::pair<hid_t, hid_t> types, int comps, const Block& b, const void* data,
             std::optional<std::uint32_t> crc, bool scalar);

 private:
  Comm c_;
  hid_t file_;
  std::string context_;
  ColumnOptions opt_;
  Handle dxpl_, dcpl_;
};

}  // namespace rockdem::h5

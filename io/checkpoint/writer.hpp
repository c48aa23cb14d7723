#pragma once
// The collective HDF5 writer of a checkpoint file: one call per dataset. Per-particle arrays
// go through the parallel-HDF5 column writer (io/h5_columns.hpp: one hyperslab per rank and
// the dataset's crc32 attribute, combined over ranks in order); data that every rank holds
// (walls, clock, ...) is written by rank 0 with the crc32 of its bytes. Any HDF5 failure
// throws std::runtime_error naming the file; io/checkpoint/write.cpp makes the ranks agree
// on it. Internal to io/checkpoint/.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/checksum.hpp"
#include "io/h5_columns.hpp"
#include "io/h5_util.hpp"
#include "parallel/comm.hpp"

namespace rockdem::ckpt {

using h5::Block;
using h5::block_of;

class Writer {
 public:
  // Creates (truncates) `path` for collective MPI-IO writes.
  Writer(const Comm& c, std::string path);

  void group(const char* name);

  // Collective: this rank's block of a global array (rows of `comps` elements).
  template <class T>
  void rows(const std::string& name, int comps, const T* data, const Block& b) {
    columns_.rows(name, comps, data, b);
  }

  // The same data on every rank (walls, clock, ...): rank 0 writes it.
  template <class T>
  void small(const std::string& name, int comps, std::size_t n, const T* data, bool scalar = false) {
    const std::uint32_t crc = crc32_bytes(0, data, n * static_cast<std::size_t>(comps) * sizeof(T));
    columns_.write(name, h5::types<T>(), comps, h5::root_block(c_, n), data, crc, scalar);
  }
  template <class T>
  void scalar(const std::string& name, const T& v) {
    small(name, 1, 1, &v, true);
  }

  // Fixed-length strings (the longest one's length), rank 0's copy.
  void strings(const std::string& name, const std::vector<std::string>& v, bool scalar = false);
  void text(const std::string& name, const std::string& s) { strings(name, {s}, true); }

  // Root attributes.
  template <class T>
  void attr(const char* name, const T& value) {
    h5::write_attribute(file_, context_, name, value);
  }

  void flush();
  // Closing writes the remaining metadata, so its failure means a broken file.
  void close();

 private:
  hid_t check(hid_t id, std::string_view what) const { return h5::check(id, context_, what); }
  static h5::Handle create(const Comm& c, const std::string& path, const std::string& context);

  Comm c_;
  std::string context_;  // "checkpoint PATH", for messages
  h5::Handle file_;
  h5::ColumnWriter columns_;
};

}  // namespace rockdem::ckpt

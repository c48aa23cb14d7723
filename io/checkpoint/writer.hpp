#pragma once
// The collective HDF5 writer of a checkpoint file: one call per dataset, which writes this
// rank's rows as a hyperslab and attaches the dataset's crc32 attribute (combined over ranks
// in order, io/checksum.hpp). Any HDF5 failure throws std::runtime_error naming the file;
// io/checkpoint/write.cpp makes the ranks agree on it. Internal to io/checkpoint/.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/checksum.hpp"
#include "io/h5_util.hpp"
#include "parallel/comm.hpp"

namespace rockdem::ckpt {

// This rank's rows [offset, offset + count) of a global array of `total` rows.
struct Block {
  hsize_t offset = 0, count = 0, total = 0;
};

// Collective: the blocks of `n` rows per rank, tiled in rank order.
Block block_of(const Comm& c, std::size_t n);

class Writer {
 public:
  // Creates (truncates) `path` for collective MPI-IO writes.
  Writer(const Comm& c, std::string path);

  void group(const char* name);

  // Collective: this rank's block of a global array (rows of `comps` elements).
  template <class T>
  void rows(const std::string& name, int comps, const T* data, const Block& b) {
    const auto [mem, disk] = h5::types<T>();
    const std::uint64_t bytes = b.count * static_cast<hsize_t>(comps) * sizeof(T);
    const std::uint32_t crc = crc32_across_ranks(c_, crc32_bytes(0, data, bytes), bytes);
    write(name, disk, mem, comps, b, data, crc, false);
  }

  // The same data on every rank (walls, clock, ...): rank 0 writes it.
  template <class T>
  void small(const std::string& name, int comps, std::size_t n, const T* data, bool scalar = false) {
    const auto [mem, disk] = h5::types<T>();
    const std::uint32_t crc = crc32_bytes(0, data, n * static_cast<std::size_t>(comps) * sizeof(T));
    write(name, disk, mem, comps, {0, c_.root() ? n : 0, n}, data, crc, scalar);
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
    const auto [mem, disk] = h5::types<T>();
    const std::string what = std::string("writing attribute ") + name;
    h5::Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
    h5::Handle a(check(H5Acreate2(file_, name, disk, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
    check(H5Awrite(a, mem, &value), what);
  }
  void attr(const char* name, const std::string& value);

  void flush();
  // Closing writes the remaining metadata, so its failure means a broken file.
  void close();
  const std::vector<std::string>& names() const { return names_; }

 private:
  [[noreturn]] void fail(std::string_view what) const;
  hid_t check(hid_t id, std::string_view what) const {
    if (id < 0) fail(what);
    return id;
  }

  void write(const std::string& name, hid_t disk, hid_t mem, int comps, const Block& b, const void* data,
             std::uint32_t crc, bool scalar);

  Comm c_;
  std::string path_;
  h5::Handle file_, dxpl_, dcpl_;
  std::vector<std::string> names_;
};

}  // namespace rockdem::ckpt

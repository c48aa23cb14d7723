#pragma once
// The collective reader of checkpoint files, and the refusal of bad ones. Opening checks
// that the file exists, is HDF5 (whose metadata checksums catch damaged headers), is ours
// and has our layout version; every read checks the dataset's type, shape and crc32.
// Every failure is a CheckpointError naming the file, raised on all ranks together
// (run_agreed, parallel/rank_agreement.hpp), so a bad file never leaves some ranks waiting.
// Internal to io/checkpoint/.
#include <hdf5.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/checkpoint/checkpoint.hpp"
#include "io/checkpoint/internal.hpp"
#include "io/checksum.hpp"
#include "io/h5_util.hpp"

namespace rockdem::ckpt {

// "float64", "int64", "uint32", "uint8", "string" or "other".
std::string type_name(hid_t t);

class Reader {
 public:
  // Collective: opens `path` and refuses it unless it is a complete checkpoint of this
  // layout version.
  Reader(const Comm& c, std::string path);

  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& msg) const;

  bool has(const std::string& name) const;

  struct Shape {
    std::vector<hsize_t> dims;  // empty for a scalar
    std::string type;
    hsize_t rows() const { return dims.empty() ? 1 : dims[0]; }
  };

  Shape shape(const std::string& name) const;

  // Collective: rows [offset, offset + count) of a global array of `total` rows (every rank
  // passes its own block; the blocks tile [0, total) in rank order).
  template <class T>
  std::vector<T> rows(const std::string& name, int comps, hsize_t offset, hsize_t count, hsize_t total) {
    std::vector<T> out(count * static_cast<hsize_t>(comps));
    std::uint32_t stored = 0;
    run_agreed<CheckpointError>(c_, [&] { stored = read_typed<T>(name, comps, offset, count, total, out.data()); });
    const std::uint64_t bytes = out.size() * sizeof(T);
    const std::uint32_t crc = crc32_across_ranks(c_, crc32_bytes(0, out.data(), bytes), bytes);
    if (crc != stored) fail(mismatch(name, stored, crc));
    return out;
  }

  // Every rank reads the whole (small) dataset; `rows` = expected rows (nullopt: any).
  template <class T>
  std::vector<T> all(const std::string& name, int comps, std::optional<hsize_t> rows = std::nullopt) {
    std::vector<T> out;
    run_agreed<CheckpointError>(c_, [&] {
      const Shape s = shape_local(name);
      const hsize_t n = s.rows();
      if (rows && n != *rows) fail(fmt::format("dataset {} has {} rows, expected {}", name, n, *rows));
      out.resize(n * static_cast<hsize_t>(comps));
      const std::uint32_t stored = read_typed<T>(name, comps, 0, n, n, out.data());
      const std::uint32_t crc = crc32_bytes(0, out.data(), out.size() * sizeof(T));
      if (crc != stored) fail(mismatch(name, stored, crc));
    });
    return out;
  }
  template <class T>
  T scalar(const std::string& name) {
    return all<T>(name, 1, 1)[0];
  }

  std::vector<std::string> strings(const std::string& name, std::optional<hsize_t> rows = std::nullopt);
  std::string text(const std::string& name) {
    const auto v = strings(name, 1);
    return v[0];
  }

  // Collective: read this rank's block of any dataset as stored and check its crc32.
  void verify(const std::string& name);

  // A root attribute, or nullopt if it is absent or of another type class.
  template <class T>
  std::optional<T> attr(const char* name) const {
    if (H5Aexists(file_, name) <= 0) return std::nullopt;
    h5::Handle a(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose);
    if (!a.valid()) return std::nullopt;
    h5::Handle t(H5Aget_type(a), H5Tclose);
    if (!t.valid() || H5Tget_class(t) != H5Tget_class(h5::types<T>().second)) return std::nullopt;
    T v{};
    if (H5Aread(a, h5::types<T>().first, &v) < 0) return std::nullopt;
    return v;
  }
  std::optional<std::string> attr_string(const char* name) const;

  // Members of a group (datasets and subgroups), in name order.
  std::vector<std::string> members(const std::string& group) const;

  CheckpointDataset describe(const std::string& name) const;

 private:
  void open();

  [[noreturn]] void fail_h5(const std::string& what) const;
  hid_t check(hid_t id, const std::string& what) const {
    if (id < 0) fail_h5(what);
    return id;
  }

  h5::Handle open_dataset(const std::string& name) const;
  Shape shape_local(const std::string& name) const;
  std::uint32_t stored_crc(hid_t d, const std::string& name) const;
  static std::string mismatch(const std::string& name, std::uint32_t stored, std::uint32_t crc);

  // Rows [offset, offset + count) into `out`, after checking type and shape; returns the
  // stored crc32 of the whole dataset.
  template <class T>
  std::uint32_t read_typed(const std::string& name, int comps, hsize_t offset, hsize_t count, hsize_t total,
                           T* out) const {
    h5::QuietErrors quiet;
    const auto [mem, disk] = h5::types<T>();
    h5::Handle d = open_dataset(name);
    h5::Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
    if (H5Tequal(t, disk) <= 0) {
      h5::Handle want(H5Tcopy(disk), H5Tclose);
      fail(fmt::format("dataset {} is {}, expected {}", name, type_name(t), type_name(want)));
    }
    h5::Handle fspace(check(H5Dget_space(d), "reading " + name), H5Sclose);
    const int nd = H5Sget_simple_extent_ndims(fspace);
    std::array<hsize_t, 2> dims{0, 0};
    if (nd > 0 && nd <= 2) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
    const bool scalar = nd == 0;
    const hsize_t rows = scalar ? 1 : dims[0];
    const bool columns_ok = comps == 1 || dims[1] == static_cast<hsize_t>(comps);
    const bool shape_ok = scalar ? (comps == 1 && total == 1) : (nd == (comps == 1 ? 1 : 2) && columns_ok);
    if (!shape_ok || rows != total)
      fail(fmt::format("dataset {} has shape {}, expected {} rows of {}", name,
                       scalar ? std::string("scalar") : fmt::format("{} x {}", dims[0], nd == 2 ? dims[1] : 1), total,
                       comps));
    if (count > 0) {
      if (scalar) {
        check(H5Dread(d, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, out), "reading " + name);
      } else {
        const std::array<hsize_t, 2> start{offset, 0}, cnt{count, static_cast<hsize_t>(comps)};
        check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr),
              "reading " + name);
        h5::Handle mspace(check(H5Screate_simple(nd, cnt.data(), nullptr), "reading " + name), H5Sclose);
        check(H5Dread(d, mem, mspace, fspace, H5P_DEFAULT, out), "reading " + name);
      }
    }
    return stored_crc(d, name);
  }

  h5::QuietErrors quiet_;  // first member: silent for the reader's whole life
  Comm c_;
  std::string path_;
  h5::Handle file_;
};

}  // namespace rockdem::ckpt

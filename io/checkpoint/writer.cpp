// The collective HDF5 writer of checkpoint files (see io/checkpoint/writer.hpp): file and
// transfer properties chosen for safety (HDF5's own metadata checksums) and speed
// (collective transfers, no fill pass), and the one function that creates a dataset,
// writes this rank's hyperslab and attaches its crc32.
#include "io/checkpoint/writer.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace rockdem::ckpt {

using h5::Handle;

Block block_of(const Comm& c, std::size_t n) {
  const long ln = static_cast<long>(n);
  return {static_cast<hsize_t>(c.exscan(ln)), static_cast<hsize_t>(n), static_cast<hsize_t>(c.sum(ln))};
}

Writer::Writer(const Comm& c, std::string path) : c_(c), path_(std::move(path)) {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "creating file access properties"), H5Pclose);
  check(H5Pset_fapl_mpio(fapl, c_.comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  // Superblock v3 and v2 object headers: HDF5 checksums all of its own metadata, so a
  // damaged header is refused by HDF5 and damaged data by our crc32 attributes.
  check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST), "H5Pset_libver_bounds");
  check(H5Pset_coll_metadata_write(fapl, true), "H5Pset_coll_metadata_write");
  file_ = Handle(check(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "creating the file"), H5Fclose);
  dxpl_ = Handle(check(H5Pcreate(H5P_DATASET_XFER), "creating transfer properties"), H5Pclose);
  check(H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  dcpl_ = Handle(check(H5Pcreate(H5P_DATASET_CREATE), "creating dataset properties"), H5Pclose);
  // Every byte is written by us: skip HDF5's fill-value pass over the allocated space.
  check(H5Pset_fill_time(dcpl_, H5D_FILL_TIME_NEVER), "H5Pset_fill_time");
}

void Writer::group(const char* name) {
  Handle g(check(H5Gcreate2(file_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), fmt::format("creating {}", name)),
           H5Gclose);
}

void Writer::strings(const std::string& name, const std::vector<std::string>& v, bool scalar) {
  std::size_t len = 1;
  for (const auto& s : v) len = std::max(len, s.size() + 1);
  std::vector<char> buf(len * v.size(), '\0');
  for (std::size_t k = 0; k < v.size(); ++k) std::memcpy(&buf[k * len], v[k].data(), v[k].size());
  Handle type(check(H5Tcopy(H5T_C_S1), "H5Tcopy"), H5Tclose);
  check(H5Tset_size(type, len), "H5Tset_size");
  const std::uint32_t crc = crc32_bytes(0, buf.data(), buf.size());
  write(name, type, type, 1, {0, c_.root() ? v.size() : 0, v.size()}, buf.data(), crc, scalar);
}

void Writer::attr(const char* name, const std::string& value) {
  const std::string what = fmt::format("writing attribute {}", name);
  Handle type(check(H5Tcopy(H5T_C_S1), what), H5Tclose);
  check(H5Tset_size(type, value.size() + 1), what);
  Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
  Handle a(check(H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
  check(H5Awrite(a, type, value.c_str()), what);
}

void Writer::flush() { check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the file"); }

void Writer::close() {
  dxpl_.close();
  dcpl_.close();
  if (file_.close() < 0) fail("closing the file");
}

void Writer::fail(std::string_view what) const {
  const std::string cause = h5::innermost_error();
  throw std::runtime_error(fmt::format("checkpoint {}: {} failed{}{}", path_, what, cause.empty() ? "" : ": ", cause));
}

void Writer::write(const std::string& name, hid_t disk, hid_t mem, int comps, const Block& b, const void* data,
                   std::uint32_t crc, bool scalar) {
  const std::string what = fmt::format("writing dataset {}", name);
  const int ndims = comps == 1 ? 1 : 2;
  const std::array<hsize_t, 2> global{b.total, static_cast<hsize_t>(comps)};
  const std::array<hsize_t, 2> local{b.count, static_cast<hsize_t>(comps)};
  const std::array<hsize_t, 2> start{b.offset, 0};
  Handle fspace(check(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(ndims, global.data(), nullptr), what),
                H5Sclose);
  Handle dset(check(H5Dcreate2(file_, name.c_str(), disk, fspace, H5P_DEFAULT, dcpl_, H5P_DEFAULT), what), H5Dclose);
  if (b.total > 0) {  // an empty array has no storage to write into
    Handle mspace(check(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(ndims, local.data(), nullptr), what),
                  H5Sclose);
    if (b.count == 0) {
      check(H5Sselect_none(fspace), what);
      check(H5Sselect_none(mspace), what);
    } else if (!scalar) {
      check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, local.data(), nullptr), what);
    }
    check(H5Dwrite(dset, mem, mspace, fspace, dxpl_, data), what);
  }
  Handle space(check(H5Screate(H5S_SCALAR), what), H5Sclose);
  Handle a(check(H5Acreate2(dset, "crc32", H5T_STD_U32LE, space, H5P_DEFAULT, H5P_DEFAULT), what), H5Aclose);
  check(H5Awrite(a, H5T_NATIVE_UINT32, &crc), what);
  names_.push_back(name);
}

}  // namespace rockdem::ckpt

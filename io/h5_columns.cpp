#include "io/h5_columns.hpp"

#include <array>

#include <fmt/format.h>

namespace rockdem::h5 {

Block block_of(const Comm& c, std::size_t n) {
  const long ln = static_cast<long>(n);
  return {static_cast<hsize_t>(c.exscan(ln)), static_cast<hsize_t>(n), static_cast<hsize_t>(c.sum(ln))};
}

ColumnWriter::ColumnWriter(const Comm& c, hid_t file, std::string context, ColumnOptions opt)
    : c_(c), file_(file), context_(std::move(context)), opt_(opt) {
  dxpl_ = Handle(check(H5Pcreate(H5P_DATASET_XFER), context_, "creating transfer properties"), H5Pclose);
  check(H5Pset_dxpl_mpio(dxpl_, H5FD_MPIO_COLLECTIVE), context_, "H5Pset_dxpl_mpio");
  if (opt_.no_fill) {
    dcpl_ = Handle(check(H5Pcreate(H5P_DATASET_CREATE), context_, "creating dataset properties"), H5Pclose);
    check(H5Pset_fill_time(dcpl_, H5D_FILL_TIME_NEVER), context_, "H5Pset_fill_time");
  }
}

void ColumnWriter::write(const std::string& name, std::pair<hid_t, hid_t> types, int comps, const Block& b,
                         const void* data, std::optional<std::uint32_t> crc, bool scalar) {
  const std::string what = fmt::format("writing dataset {}", name);
  const int ndims = comps == 1 ? 1 : 2;
  const std::array<hsize_t, 2> global{b.total, static_cast<hsize_t>(comps)};
  const std::array<hsize_t, 2> local{b.count, static_cast<hsize_t>(comps)};
  const std::array<hsize_t, 2> start{b.offset, 0};
  auto space = [&](const std::array<hsize_t, 2>& dims) {
    return Handle(check(scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(ndims, dims.data(), nullptr), context_, what),
                  H5Sclose);
  };
  Handle fspace = space(global);
  const hid_t dcpl = dcpl_.valid() ? hid_t(dcpl_) : H5P_DEFAULT;
  Handle dset(check(H5Dcreate2(file_, name.c_str(), types.second, fspace, H5P_DEFAULT, dcpl, H5P_DEFAULT), context_,
                    what),
              H5Dclose);
  // An empty global array has no storage to write into (parallel HDF5 then fails with an
  // address overflow); every rank sees the same total, so all skip together.
  if (b.total > 0) {
    Handle mspace = space(local);
    if (b.count == 0) {
      check(H5Sselect_none(fspace), context_, what);
      check(H5Sselect_none(mspace), context_, what);
    } else if (!scalar) {
      check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, local.data(), nullptr), context_, what);
    }
    check(H5Dwrite(dset, types.first, mspace, fspace, dxpl_, data), context_, what);
  }
  if (crc) write_attribute(dset, context_, "crc32", *crc);
}

}  // namespace rockdem::h5

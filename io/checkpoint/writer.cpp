// The collective HDF5 writer of checkpoint files (see io/checkpoint/writer.hpp): file
// properties chosen for safety (HDF5's own metadata checksums) and speed (collective
// metadata writes; the columns skip the fill pass and use collective transfers).
#include "io/checkpoint/writer.hpp"

#include <algorithm>
#include <cstring>
#include <utility>

#include <fmt/format.h>

namespace rockdem::ckpt {

using h5::Handle;

Handle Writer::create(const Comm& c, const std::string& path, const std::string& context) {
  Handle fapl(h5::check(H5Pcreate(H5P_FILE_ACCESS), context, "creating file access properties"), H5Pclose);
  h5::check(H5Pset_fapl_mpio(fapl, c.comm, MPI_INFO_NULL), context, "H5Pset_fapl_mpio");
  // Superblock v3 and v2 object headers: HDF5 checksums all of its own metadata, so a
  // damaged header is refused by HDF5 and damaged data by our crc32 attributes.
  h5::check(H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_LATEST), context, "H5Pset_libver_bounds");
  h5::check(H5Pset_coll_metadata_write(fapl, true), context, "H5Pset_coll_metadata_write");
  return Handle(h5::check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), context, "creating the file"),
                H5Fclose);
}

Writer::Writer(const Comm& c, std::string path)
    : c_(c),
      context_("checkpoint " + path),
      file_(create(c, path, context_)),
      columns_(c, file_, context_, {.crc32 = true, .no_fill = true}) {}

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
  columns_.write(name, {type, type}, 1, h5::root_block(c_, v.size()), buf.data(), crc, scalar);
}

void Writer::flush() { check(H5Fflush(file_, H5F_SCOPE_GLOBAL), "flushing the file"); }

void Writer::close() {
  if (file_.close() < 0) h5::fail(context_, "closing the file");
}

}  // namespace rockdem::ckpt

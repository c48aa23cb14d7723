// The checkpoint reader (see io/checkpoint/reader.hpp): opening and refusing files that are
// missing, truncated, corrupt, foreign or of another layout version, and the untyped reads
// (strings, attributes, group listings, whole-dataset verification in bounded memory).
// Every message names the file and, where it helps, says what probably happened.
#include "io/checkpoint/reader.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <utility>

#include "rockdem_version.hpp"

namespace rockdem::ckpt {

namespace fs = std::filesystem;
using h5::Handle;

std::string type_name(hid_t t) {
  switch (H5Tget_class(t)) {
    case H5T_FLOAT: return fmt::format("float{}", 8 * H5Tget_size(t));
    case H5T_INTEGER: return fmt::format("{}int{}", H5Tget_sign(t) == H5T_SGN_NONE ? "u" : "", 8 * H5Tget_size(t));
    case H5T_STRING: return "string";
    default: return "other";
  }
}

Reader::Reader(const Comm& c, std::string path) : quiet_(), c_(c), path_(std::move(path)) {
  run_agreed<CheckpointError>(c_, [&] { open(); });
}

void Reader::fail(const std::string& msg) const { throw CheckpointError(fmt::format("checkpoint {}: {}", path_, msg)); }

bool Reader::has(const std::string& name) const {
  // Each component must exist before H5Lexists may be asked about the next one.
  std::string part;
  std::stringstream ss(name.substr(1));
  std::string so_far;
  while (std::getline(ss, part, '/')) {
    so_far += "/" + part;
    if (H5Lexists(file_, so_far.c_str(), H5P_DEFAULT) <= 0) return false;
  }
  return true;
}

Reader::Shape Reader::shape(const std::string& name) const {
  Shape s;
  run_agreed<CheckpointError>(c_, [&] { s = shape_local(name); });
  return s;
}

std::vector<std::string> Reader::strings(const std::string& name, std::optional<hsize_t> rows) {
  std::vector<std::string> out;
  run_agreed<CheckpointError>(c_, [&] {
    Handle d = open_dataset(name);
    Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
    if (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) != 0)
      fail(fmt::format("dataset {} is not a fixed-length string", name));
    const std::size_t len = H5Tget_size(t);
    const Shape s = shape_local(name);
    const hsize_t n = s.rows();
    if (rows && n != *rows) fail(fmt::format("dataset {} has {} rows, expected {}", name, n, *rows));
    std::vector<char> buf(len * n);
    if (n > 0) check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "reading " + name);
    const std::uint32_t crc = crc32_bytes(0, buf.data(), buf.size());
    const std::uint32_t stored = stored_crc(d, name);
    if (crc != stored) fail(mismatch(name, stored, crc));
    for (hsize_t k = 0; k < n; ++k) {
      const char* s0 = &buf[k * len];
      out.emplace_back(s0, strnlen(s0, len));
    }
  });
  return out;
}

void Reader::verify(const std::string& name) {
  std::uint32_t stored = 0, local = 0;
  std::uint64_t bytes = 0;
  run_agreed<CheckpointError>(c_, [&] {
    Handle d = open_dataset(name);
    Handle t(check(H5Dget_type(d), "reading " + name), H5Tclose);
    const std::size_t esize = H5Tget_size(t);
    Handle fspace(check(H5Dget_space(d), "reading " + name), H5Sclose);
    const int nd = H5Sget_simple_extent_ndims(fspace);
    std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(nd, 0)));
    if (nd > 0) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
    const hsize_t rows = dims.empty() ? 1 : dims[0];
    hsize_t per_row = 1;
    for (std::size_t k = 1; k < dims.size(); ++k) per_row *= dims[k];
    const hsize_t lo = rows * static_cast<hsize_t>(c_.rank) / c_.size;
    const hsize_t hi = rows * static_cast<hsize_t>(c_.rank + 1) / c_.size;
    stored = stored_crc(d, name);
    // Bounded memory: read the block in pieces of about 64 MiB.
    const hsize_t piece = std::max<hsize_t>(1, (64u << 20) / std::max<hsize_t>(1, per_row * esize));
    std::vector<char> buf;
    for (hsize_t r0 = lo; r0 < hi; r0 += piece) {
      const hsize_t nr = std::min(piece, hi - r0);
      buf.resize(nr * per_row * esize);
      if (dims.empty()) {
        check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "reading " + name);
      } else {
        std::vector<hsize_t> start(dims.size(), 0), cnt = dims;
        start[0] = r0;
        cnt[0] = nr;
        check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr),
              "reading " + name);
        Handle mspace(check(H5Screate_simple(nd, cnt.data(), nullptr), "reading " + name), H5Sclose);
        check(H5Dread(d, t, mspace, fspace, H5P_DEFAULT, buf.data()), "reading " + name);
      }
      local = crc32_bytes(local, buf.data(), buf.size());
      bytes += buf.size();
    }
  });
  const std::uint32_t crc = crc32_across_ranks(c_, local, bytes);
  if (crc != stored) fail(mismatch(name, stored, crc));
}

std::optional<std::string> Reader::attr_string(const char* name) const {
  if (H5Aexists(file_, name) <= 0) return std::nullopt;
  Handle a(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return std::nullopt;
  Handle t(H5Aget_type(a), H5Tclose);
  if (!t.valid() || H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) != 0) return std::nullopt;
  std::string v(H5Tget_size(t), '\0');
  if (H5Aread(a, t, v.data()) < 0) return std::nullopt;
  v.resize(strnlen(v.c_str(), v.size()));
  return v;
}

std::vector<std::string> Reader::members(const std::string& group) const {
  std::vector<std::string> out;
  run_agreed<CheckpointError>(c_, [&] {
    h5::QuietErrors quiet;
    if (!has(group)) return;
    Handle g(check(H5Gopen2(file_, group.c_str(), H5P_DEFAULT), "opening " + group), H5Gclose);
    H5G_info_t info;
    check(H5Gget_info(g, &info), "listing " + group);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      const ssize_t len = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
      if (len < 0) fail_h5("listing " + group);
      std::string s(static_cast<std::size_t>(len) + 1, '\0');
      H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(), H5P_DEFAULT);
      s.resize(static_cast<std::size_t>(len));
      out.push_back(s);
    }
  });
  return out;
}

CheckpointDataset Reader::describe(const std::string& name) const {
  CheckpointDataset ds;
  ds.name = name;
  run_agreed<CheckpointError>(c_, [&] {
    const Shape s = shape_local(name);
    ds.dims.assign(s.dims.begin(), s.dims.end());
    ds.type = s.type;
    Handle d = open_dataset(name);
    ds.crc = stored_crc(d, name);
    const haddr_t off = H5Dget_offset(d);
    ds.offset = off == HADDR_UNDEF ? 0 : static_cast<std::uint64_t>(off);
  });
  return ds;
}

// The refusals, cheapest check first, each saying what the file probably is.
void Reader::open() {
  std::error_code ec;
  if (!fs::exists(path_, ec)) fail("no such file");
  if (!fs::is_regular_file(path_, ec)) fail("not a regular file");
  const auto size = fs::file_size(path_, ec);
  if (ec) fail(fmt::format("cannot read the file size ({})", ec.message()));
  if (size == 0) fail("the file is empty (truncated)");
  h5::QuietErrors quiet;
  if (H5Fis_hdf5(path_.c_str()) <= 0) fail("not an HDF5 file (truncated or corrupt?)");
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (!fapl.valid() || H5Pset_fapl_mpio(fapl, c_.comm, MPI_INFO_NULL) < 0) fail_h5("setting up MPI-IO");
  const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDONLY, fapl);
  if (f < 0) {
    const std::string cause = h5::innermost_error();
    if (cause.find("truncated") != std::string::npos)
      fail(fmt::format("the file is truncated ({}): an incomplete write or a cut copy", cause));
    fail(fmt::format("cannot be opened as HDF5 ({}): the file is corrupt", cause));
  }
  file_ = Handle(f, H5Fclose);
  const auto format = attr_string("format");
  if (!format || *format != kFormat) fail("not a rockdem checkpoint (its root has no format = \"rockdem checkpoint\")");
  const auto layout = attr<std::int32_t>("layout_version");
  if (!layout) fail("no layout_version attribute: not a complete rockdem checkpoint");
  if (*layout != kCheckpointLayoutVersion) {
    const auto ver = attr_string("rockdem_version").value_or("?");
    const auto git = attr_string("git_revision").value_or("?");
    fail(
        fmt::format("layout version {} (written by rockdem {}, git {}); this rockdem {} reads layout version {} "
                    "only",
                    *layout, ver, git, kVersion, kCheckpointLayoutVersion));
  }
}

void Reader::fail_h5(const std::string& what) const {
  const std::string cause = h5::innermost_error();
  fail(fmt::format("{} failed{}{} (the file is corrupt or incomplete)", what, cause.empty() ? "" : ": ", cause));
}

Handle Reader::open_dataset(const std::string& name) const {
  h5::QuietErrors quiet;
  if (!has(name)) fail(fmt::format("dataset {} is missing", name));
  return Handle(check(H5Dopen2(file_, name.c_str(), H5P_DEFAULT), "opening " + name), H5Dclose);
}

Reader::Shape Reader::shape_local(const std::string& name) const {
  h5::QuietErrors quiet;
  Shape s;
  Handle d = open_dataset(name);
  Handle sp(check(H5Dget_space(d), "reading the shape of " + name), H5Sclose);
  const int nd = H5Sget_simple_extent_ndims(sp);
  if (nd < 0) fail_h5("reading the shape of " + name);
  s.dims.resize(static_cast<std::size_t>(nd));
  if (nd > 0) H5Sget_simple_extent_dims(sp, s.dims.data(), nullptr);
  Handle t(check(H5Dget_type(d), "reading the type of " + name), H5Tclose);
  s.type = type_name(t);
  return s;
}

std::uint32_t Reader::stored_crc(hid_t d, const std::string& name) const {
  if (H5Aexists(d, "crc32") <= 0) fail(fmt::format("dataset {} has no crc32 attribute", name));
  Handle a(check(H5Aopen(d, "crc32", H5P_DEFAULT), "reading the crc32 of " + name), H5Aclose);
  std::uint32_t v = 0;
  check(H5Aread(a, H5T_NATIVE_UINT32, &v), "reading the crc32 of " + name);
  return v;
}

std::string Reader::mismatch(const std::string& name, std::uint32_t stored, std::uint32_t crc) {
  return fmt::format("checksum mismatch in {} (stored crc32 {:08x}, computed {:08x}): the file is corrupt", name,
                     stored, crc);
}

}  // namespace rockdem::ckpt

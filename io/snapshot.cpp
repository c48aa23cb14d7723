#include "io/snapshot.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>

#include <fmt/format.h>

#include "io/h5_util.hpp"
#include "parallel/rank_agreement.hpp"
#include "rockdem_version.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

// Fields written to every snapshot, looked up by name in field_table() so the snapshot
// follows the table's members and types. /rank is not a particle field: it is appended.
constexpr std::array<std::string_view, 6> kSnapshotFields{
    "position", "velocity", "angular_velocity", "radius", "temperature", "gid"};

// ---------------------------------------------------------------------------------------
// HDF5 plumbing: failures become exceptions naming the file and the call.

[[noreturn]] void fail(const std::string& path, std::string_view what) {
  const std::string cause = h5::innermost_error();
  throw std::runtime_error(fmt::format("snapshot {}: {} failed{}{}", path, what,
                                       cause.empty() ? "" : ": ", cause));
}

// Negative ids and statuses are HDF5's only failure signal.
hid_t check(hid_t id, const std::string& path, std::string_view what) {
  if (id < 0) fail(path, what);
  return id;
}

using h5::Handle;
template <class T>
std::pair<hid_t, hid_t> hdf5_types() {
  return h5::types<T>();
}

// This rank's rows [offset, offset + count) of a global array of `total` rows.
struct Block {
  hsize_t offset = 0;
  hsize_t count = 0;
  hsize_t total = 0;
};

// One column to write: this rank's block of rows, `comps` elements each, starting at `data`.
struct Column {
  std::string_view name;
  int comps;
  std::pair<hid_t, hid_t> types;  // memory, file
  const void* data;
};

// Collective: every rank creates the dataset and writes its block; a rank with no rows
// selects nothing but still joins, because collective MPI-IO needs every rank present.
void write_column(hid_t file, hid_t dxpl, const std::string& path, const Column& c, const Block& b) {
  const int ndims = c.comps == 1 ? 1 : 2;
  const std::array<hsize_t, 2> global{b.total, static_cast<hsize_t>(c.comps)};
  const std::array<hsize_t, 2> local{b.count, static_cast<hsize_t>(c.comps)};
  const std::array<hsize_t, 2> start{b.offset, 0};
  const std::string what = fmt::format("writing dataset /{}", c.name);

  Handle fspace(check(H5Screate_simple(ndims, global.data(), nullptr), path, what), H5Sclose);
  Handle mspace(check(H5Screate_simple(ndims, local.data(), nullptr), path, what), H5Sclose);
  Handle dset(check(H5Dcreate2(file, std::string("/").append(c.name).c_str(), c.types.second, fspace,
                               H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    path, what),
              H5Dclose);
  // An empty global array has no storage to write into (parallel HDF5 then fails with an
  // address overflow); every rank sees the same total, so all skip together.
  if (b.total == 0) return;
  if (b.count == 0) {
    check(H5Sselect_none(fspace), path, what);
    check(H5Sselect_none(mspace), path, what);
  } else {
    check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, local.data(), nullptr), path,
          what);
  }
  check(H5Dwrite(dset, c.types.first, mspace, fspace, dxpl, c.data), path, what);
}

// Attributes are metadata: every rank writes the same value (collective in parallel HDF5).
template <class T>
void write_attribute(hid_t file, const std::string& path, const char* name, const T& value) {
  const std::string what = fmt::format("writing attribute {}", name);
  const auto [mem, disk] = hdf5_types<T>();
  Handle space(check(H5Screate(H5S_SCALAR), path, what), H5Sclose);
  Handle attr(check(H5Acreate2(file, name, disk, space, H5P_DEFAULT, H5P_DEFAULT), path, what), H5Aclose);
  check(H5Awrite(attr, mem, &value), path, what);
}

void write_string_attribute(hid_t file, const std::string& path, const char* name, const std::string& value) {
  const std::string what = fmt::format("writing attribute {}", name);
  Handle type(check(H5Tcopy(H5T_C_S1), path, what), H5Tclose);
  check(H5Tset_size(type, value.size() + 1), path, what);  // C_S1 is null-terminated
  Handle space(check(H5Screate(H5S_SCALAR), path, what), H5Sclose);
  Handle attr(check(H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT), path, what), H5Aclose);
  check(H5Awrite(attr, type, value.c_str()), path, what);
}

// The snapshot columns of `p`, pointing straight into its arrays (no copies): HDF5 reads
// only the first n_owned rows, so ghosts behind them are never written.
std::vector<Column> particle_columns(const ParticleStore& p) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as N x 3 doubles");
  std::vector<Column> cols;
  for (std::string_view name : kSnapshotFields) {
    const auto fields = field_table();
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const FieldInfo& f) { return f.name == name; });
    if (it == fields.end()) throw std::logic_error(fmt::format("snapshot field '{}' is not in field_table()", name));
    std::visit(
        [&](auto mem) {
          const auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          if constexpr (std::is_same_v<T, Vec3>)
            cols.push_back({it->name, 3, hdf5_types<double>(), arr.data()});
          else
            cols.push_back({it->name, 1, hdf5_types<T>(), arr.data()});
        },
        it->member);
  }
  return cols;
}

// The whole .h5 file, collectively. Throws on the first failing HDF5 call.
void write_h5(const std::string& path, const Comm& comm, const ParticleStore& p, long step, double time,
              const Block& b) {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), path, "creating file access properties"), H5Pclose);
  check(H5Pset_fapl_mpio(fapl, comm.comm, MPI_INFO_NULL), path, "H5Pset_fapl_mpio");
  Handle file(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), path, "creating the file"),
              H5Fclose);
  Handle dxpl(check(H5Pcreate(H5P_DATASET_XFER), path, "creating transfer properties"), H5Pclose);
  check(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE), path, "H5Pset_dxpl_mpio");

  for (const Column& c : particle_columns(p)) write_column(file, dxpl, path, c, b);
  const std::vector<std::int32_t> owner(b.count, comm.rank);
  write_column(file, dxpl, path, {"rank", 1, hdf5_types<std::int32_t>(), owner.data()}, b);

  write_attribute(file, path, "time", time);
  write_attribute(file, path, "step", static_cast<std::int64_t>(step));
  write_attribute(file, path, "count", static_cast<std::int64_t>(b.total));
  write_string_attribute(file, path, "rockdem_version", kGitRevision);
  // Closing writes the remaining metadata, so its failure means a broken file.
  if (file.close() < 0) fail(path, "closing the file");
}

// ---------------------------------------------------------------------------------------
// XDMF index (rank 0 only).

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// One HDF5-backed DataItem; `dims` is "N" or "N 3".
std::string data_item(const std::string& dims, std::string_view type, int precision, const std::string& file,
                      std::string_view dataset) {
  return fmt::format(
      "          <DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:/{}</DataItem>\n",
      dims, type, precision, xml_escape(file), dataset);
}

std::string attribute(std::string_view name, bool vector, std::string_view type, int precision, long n,
                      const std::string& file) {
  const std::string dims = vector ? fmt::format("{} 3", n) : fmt::format("{}", n);
  return fmt::format("        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n", name,
                     vector ? "Vector" : "Scalar") +
         data_item(dims, type, precision, file, name) + "        </Attribute>\n";
}

// One Uniform grid per snapshot. Polyvertex makes every particle its own one-node cell,
// so node-centred attributes colour the points.
std::string xdmf_grid(const SnapshotSeries::Entry& e) {
  std::string g = fmt::format("      <Grid Name=\"step_{:08d}\" GridType=\"Uniform\">\n", e.step);
  g += fmt::format("        <Time Value=\"{}\"/>\n", e.time);
  g += fmt::format("        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\"/>\n",
                   e.count);
  g += "        <Geometry GeometryType=\"XYZ\">\n";
  g += data_item(fmt::format("{} 3", e.count), "Float", 8, e.file, "position");
  g += "        </Geometry>\n";
  g += attribute("radius", false, "Float", 8, e.count, e.file);
  g += attribute("temperature", false, "Float", 8, e.count, e.file);
  g += attribute("gid", false, "Int", 8, e.count, e.file);
  g += attribute("rank", false, "Int", 4, e.count, e.file);
  g += attribute("velocity", true, "Float", 8, e.count, e.file);
  g += attribute("angular_velocity", true, "Float", 8, e.count, e.file);
  g += "      </Grid>\n";
  return g;
}

std::string xdmf_text(std::string_view base, const std::vector<SnapshotSeries::Entry>& entries) {
  std::string text = "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n";
  text += fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                      xml_escape(base));
  for (const SnapshotSeries::Entry& e : entries) text += xdmf_grid(e);
  text += "    </Grid>\n  </Domain>\n</Xdmf>\n";
  return text;
}

// Write to a sibling temporary and rename over the target: rename is atomic on POSIX, so a
// reader (or a crash) sees either the previous index or the new one, never half of one.
void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error(fmt::format("snapshot {}: writing {} failed", path, tmp));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error(fmt::format("snapshot {}: renaming {} failed: {}", path, tmp, ec.message()));
}

void make_folder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(fmt::format("snapshot {}: creating the folder failed: {}", dir, ec.message()));
}

}  // namespace

SnapshotSeries::SnapshotSeries(std::string dir, std::string base) : dir_(std::move(dir)), base_(std::move(base)) {}

std::string SnapshotSeries::xdmf_path() const { return (fs::path(dir_) / (base_ + ".xdmf")).string(); }

std::string SnapshotSeries::write(const Comm& comm, const ParticleStore& p, long step, double time) {
  const std::string file = fmt::format("{}_{:08d}.h5", base_, step);
  const std::string path = (fs::path(dir_) / file).string();

  // Only rank 0 touches the folder; the others pass the agreement after it exists, so
  // their H5Fcreate finds it.
  run_agreed_on_root(comm, [&] { make_folder(dir_); });

  const long n = static_cast<long>(p.n_owned);
  const Block block{static_cast<hsize_t>(comm.exscan(n)), static_cast<hsize_t>(n),
                    static_cast<hsize_t>(comm.sum(n))};
  run_agreed(comm, [&] {
    h5::QuietErrors quiet;
    write_h5(path, comm, p, step, time, block);
  });

  // Rewriting a step replaces its entry instead of listing the same file twice.
  std::erase_if(entries_, [&](const Entry& e) { return e.step == step; });
  entries_.push_back({step, time, static_cast<long>(block.total), file});

  run_agreed_on_root(comm, [&] { write_file_atomically(xdmf_path(), xdmf_text(base_, entries_)); });
  return path;
}

}  // namespace rockdem

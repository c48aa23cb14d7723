#include "io/snapshot.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "io/h5_columns.hpp"
#include "io/h5_util.hpp"
#include "parallel/rank_agreement.hpp"
#include "rockdem_version.hpp"

namespace rockdem {
namespace {

namespace fs = std::filesystem;

// Fields written to every snapshot, looked up by name in field_table() so the snapshot
// follows the table's members and types. /rank is not a particle field: it is appended.
constexpr std::array<std::string_view, 6> kSnapshotFields{"position", "velocity",    "angular_velocity",
                                                          "radius",   "temperature", "gid"};

using h5::Handle;

// Every snapshot field of `p`, straight from its arrays (no copies): only the first n_owned
// rows are written, so ghosts behind them never are.
void write_particle_columns(h5::ColumnWriter& columns, const ParticleStore& p, const h5::Block& b) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 arrays are written as N x 3 doubles");
  const auto fields = field_table();
  for (std::string_view name : kSnapshotFields) {
    const auto it = std::find_if(fields.begin(), fields.end(), [&](const FieldInfo& f) { return f.name == name; });
    if (it == fields.end()) throw std::logic_error(fmt::format("snapshot field '{}' is not in field_table()", name));
    const std::string dataset = fmt::format("/{}", name);
    std::visit(
        [&](auto mem) {
          const auto& arr = p.*mem;
          using T = typename std::decay_t<decltype(arr)>::value_type;
          if constexpr (std::is_same_v<T, Vec3>)
            columns.rows(dataset, 3, reinterpret_cast<const double*>(arr.data()), b);
          else
            columns.rows(dataset, 1, arr.data(), b);
        },
        it->member);
  }
}

// The whole .h5 file, collectively. Throws on the first failing HDF5 call.
void write_h5(const std::string& path, const Comm& comm, const ParticleStore& p, long step, double time,
              const h5::Block& b) {
  const std::string context = "snapshot " + path;
  Handle fapl(h5::check(H5Pcreate(H5P_FILE_ACCESS), context, "creating file access properties"), H5Pclose);
  h5::check(H5Pset_fapl_mpio(fapl, comm.comm, MPI_INFO_NULL), context, "H5Pset_fapl_mpio");
  Handle file(h5::check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), context, "creating the file"),
              H5Fclose);
  h5::ColumnWriter columns(comm, file, context);
  write_particle_columns(columns, p, b);
  const std::vector<std::int32_t> owner(b.count, comm.rank);
  columns.rows("/rank", 1, owner.data(), b);

  h5::write_attribute(file, context, "time", time);
  h5::write_attribute(file, context, "step", static_cast<std::int64_t>(step));
  h5::write_attribute(file, context, "count", static_cast<std::int64_t>(b.total));
  h5::write_attribute(file, context, "rockdem_version", std::string(kGitRevision));
  // Closing writes the remaining metadata, so its failure means a broken file.
  if (file.close() < 0) h5::fail(context, "closing the file");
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
  text += fmt::format("    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", xml_escape(base));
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

void SnapshotSeries::resume(const Comm& comm, long after_step) {
  // Every rank reads the index (entries are kept on every rank); the barrier keeps rank 0
  // from rewriting it before all have read it.
  entries_.clear();
  std::ifstream in(xdmf_path());
  if (in) {
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    static const std::regex grid(
        R"re(<Grid Name="step_([0-9]+)" GridType="Uniform">\s*<Time Value="([^"]+)"/>\s*<Topology [^>]*NumberOfElements="([0-9]+)")re");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), grid); it != std::sregex_iterator(); ++it) {
      const long step = std::stol((*it)[1].str());
      if (step > after_step) continue;
      entries_.push_back(
          {step, std::stod((*it)[2].str()), std::stol((*it)[3].str()), fmt::format("{}_{:08d}.h5", base_, step)});
    }
  }
  comm.barrier();
}

std::string SnapshotSeries::write(const Comm& comm, const ParticleStore& p, long step, double time) {
  const std::string file = fmt::format("{}_{:08d}.h5", base_, step);
  const std::string path = (fs::path(dir_) / file).string();

  // Only rank 0 touches the folder; the others pass the agreement after it exists, so
  // their H5Fcreate finds it.
  run_agreed_on_root(comm, [&] { make_folder(dir_); });

  const h5::Block block = h5::block_of(comm, p.n_owned);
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

// Snapshot output: every rank writes its owned particles collectively, then rank 0 reads
// the file back serially and checks every row against values derived from the gid alone.
// All collective calls come before any REQUIRE, so a failed check on rank 0 cannot leave
// the other ranks waiting in a collective.
#include <catch2/catch.hpp>
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/snapshot.hpp"

namespace {

using namespace rockdem;
namespace fs = std::filesystem;

// --- particles with known values -------------------------------------------------------

GlobalId gid_of(int rank, int i) { return 1000 * rank + i; }
Vec3 position_of(GlobalId g) { return {0.1 * g, -0.5 * g, 1.0 + 0.25 * g}; }
Vec3 velocity_of(GlobalId g) { return {1.0 + g, 2.0, -3.0 * g}; }
Vec3 spin_of(GlobalId g) { return {0.0, 7.0 * g, 0.5}; }
double radius_of(GlobalId g) { return 0.01 + 1e-4 * g; }
double temperature_of(GlobalId g) { return 300.0 + g; }

// `n` owned particles plus one ghost behind them, which must not reach the file.
ParticleStore make_store(int rank, int n) {
  ParticleStore p;
  for (int i = 0; i < n; ++i) {
    const GlobalId g = gid_of(rank, i);
    const std::size_t k = p.add_owned(g, position_of(g), radius_of(g), 2600.0);
    p.v[k] = velocity_of(g);
    p.w[k] = spin_of(g);
    p.temp[k] = temperature_of(g);
  }
  const std::size_t ghost = p.push_back_default();
  p.gid[ghost] = -1;
  p.x[ghost] = Vec3(9e9, 9e9, 9e9);
  return p;
}

// Rows the file must hold, in rank-block order (the exclusive scan of owned counts).
template <class CountOf>
std::vector<GlobalId> expected_gids(int n_ranks, CountOf count_of) {
  std::vector<GlobalId> out;
  for (int r = 0; r < n_ranks; ++r)
    for (int i = 0; i < count_of(r); ++i) out.push_back(gid_of(r, i));
  return out;
}

// A folder unique to this run: rank 0's pid, broadcast so every rank agrees on the name.
std::string unique_dir(const Comm& comm, const char* tag) {
  long pid = comm.root() ? static_cast<long>(getpid()) : 0;
  MPI_Bcast(&pid, 1, MPI_LONG, 0, comm.comm);
  return fmt::format("/tmp/rockdem_test_snapshot_{}_{}", tag, pid);
}

// Rank 0 removes the folder even when a REQUIRE aborts the test case.
struct RemoveOnExit {
  const Comm& comm;
  std::string dir;
  ~RemoveOnExit() {
    std::error_code ec;
    if (comm.root()) fs::remove_all(dir, ec);
  }
};

// --- serial read-back (rank 0) ---------------------------------------------------------

template <class T>
struct Dataset {
  std::vector<hsize_t> dims;  // empty when the dataset is missing
  std::vector<T> data;
};

template <class T>
Dataset<T> read_dataset(hid_t file, const char* name, hid_t mem_type) {
  Dataset<T> out;
  const hid_t dset = H5Dopen2(file, name, H5P_DEFAULT);
  if (dset < 0) return out;
  const hid_t space = H5Dget_space(dset);
  out.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, out.dims.data(), nullptr);
  out.data.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!out.data.empty()) H5Dread(dset, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data.data());
  H5Sclose(space);
  H5Dclose(dset);
  return out;
}

template <class T>
T read_attribute(hid_t file, const char* name, hid_t mem_type) {
  T value{};
  const hid_t attr = H5Aopen(file, name, H5P_DEFAULT);
  if (attr < 0) return value;
  H5Aread(attr, mem_type, &value);
  H5Aclose(attr);
  return value;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

Vec3 row3(const Dataset<double>& d, std::size_t k) { return {d.data[3 * k], d.data[3 * k + 1], d.data[3 * k + 2]}; }

// Checks one .h5 file completely against `gids` (expected rows, in order).
void check_h5(const std::string& path, const std::vector<GlobalId>& gids, long step, double time) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const auto n = static_cast<hsize_t>(gids.size());
  const auto x = read_dataset<double>(file, "/position", H5T_NATIVE_DOUBLE);
  const auto v = read_dataset<double>(file, "/velocity", H5T_NATIVE_DOUBLE);
  const auto w = read_dataset<double>(file, "/angular_velocity", H5T_NATIVE_DOUBLE);
  const auto r = read_dataset<double>(file, "/radius", H5T_NATIVE_DOUBLE);
  const auto t = read_dataset<double>(file, "/temperature", H5T_NATIVE_DOUBLE);
  const auto g = read_dataset<std::int64_t>(file, "/gid", H5T_NATIVE_INT64);
  const auto owner = read_dataset<std::int32_t>(file, "/rank", H5T_NATIVE_INT32);
  const auto a_time = read_attribute<double>(file, "time", H5T_NATIVE_DOUBLE);
  const auto a_step = read_attribute<std::int64_t>(file, "step", H5T_NATIVE_INT64);
  const auto a_count = read_attribute<std::int64_t>(file, "count", H5T_NATIVE_INT64);
  H5Fclose(file);

  CHECK(a_time == time);
  CHECK(a_step == step);
  CHECK(a_count == static_cast<std::int64_t>(n));
  for (const auto* dims : {&x.dims, &v.dims, &w.dims}) CHECK(*dims == std::vector<hsize_t>{n, 3});
  for (const auto* dims : {&r.dims, &t.dims, &g.dims, &owner.dims}) CHECK(*dims == std::vector<hsize_t>{n});
  REQUIRE(g.data.size() == gids.size());

  std::map<GlobalId, int> seen;
  for (GlobalId id : g.data) ++seen[id];
  for (GlobalId id : gids) CHECK(seen[id] == 1);
  CHECK(seen.size() == gids.size());  // nothing extra, e.g. the ghost

  CHECK(g.data == gids);  // rank blocks in rank order
  for (std::size_t k = 0; k < gids.size(); ++k) {
    const GlobalId id = g.data[k];
    INFO("row " << k << ", gid " << id);
    CHECK(row3(x, k) == position_of(id));
    CHECK(row3(v, k) == velocity_of(id));
    CHECK(row3(w, k) == spin_of(id));
    CHECK(r.data[k] == radius_of(id));
    CHECK(t.data[k] == temperature_of(id));
    CHECK(owner.data[k] == id / 1000);
  }
}

}  // namespace

TEST_CASE("snapshots store every rank's owned particles and an XDMF index", "[snapshot]") {
  const Comm comm = Comm::world();
  const std::string dir = unique_dir(comm, "series");
  RemoveOnExit cleanup{comm, dir};
  auto count_of = [](int rank) { return 3 + 2 * rank; };
  const ParticleStore p = make_store(comm.rank, count_of(comm.rank));

  SnapshotSeries series(dir, "particles");
  const std::string first = series.write(comm, p, 7, 0.125);
  const std::string xdmf_after_first = comm.root() ? read_text(series.xdmf_path()) : "";
  const std::string second = series.write(comm, p, 1234, 2.5);
  if (!comm.root()) return;

  const std::vector<GlobalId> gids = expected_gids(comm.size, count_of);
  CHECK(first == dir + "/particles_00000007.h5");
  CHECK(second == dir + "/particles_00001234.h5");
  check_h5(first, gids, 7, 0.125);
  check_h5(second, gids, 1234, 2.5);

  const std::string n_elements = fmt::format("NumberOfElements=\"{}\"", gids.size());
  CHECK(occurrences(xdmf_after_first, "<Grid Name=\"step_") == 1);
  CHECK(xdmf_after_first.find("particles_00000007.h5:/position") != std::string::npos);

  const std::string xdmf = read_text(series.xdmf_path());
  INFO(xdmf);
  CHECK(xdmf.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(occurrences(xdmf, "<Grid Name=\"step_") == 2);
  CHECK(occurrences(xdmf, "TopologyType=\"Polyvertex\"") == 2);
  CHECK(occurrences(xdmf, n_elements) == 2);
  CHECK(xdmf.find("particles_00000007.h5:/position") != std::string::npos);
  CHECK(xdmf.find("particles_00001234.h5:/position") != std::string::npos);
  CHECK(xdmf.find("<Time Value=\"2.5\"/>") != std::string::npos);
  for (const char* name : {"radius", "temperature", "gid", "rank", "velocity", "angular_velocity"})
    CHECK(xdmf.find(fmt::format("<Attribute Name=\"{}\"", name)) != std::string::npos);
  CHECK(xdmf.find(dir) == std::string::npos);  // relative names: the folder can move
  CHECK_FALSE(fs::exists(series.xdmf_path() + ".tmp"));
}

TEST_CASE("a restarted snapshot series lists the snapshots up to the checkpoint, then its own", "[snapshot]") {
  const Comm comm = Comm::world();
  const std::string dir = unique_dir(comm, "resume");
  RemoveOnExit cleanup{comm, dir};
  const ParticleStore p = make_store(comm.rank, 2 + comm.rank);
  {
    SnapshotSeries series(dir, "particles");
    for (long step : {7L, 1234L, 2000L}) series.write(comm, p, step, 0.1 / 3.0 * static_cast<double>(step));
  }
  SnapshotSeries resumed(dir, "particles");
  resumed.resume(comm, 1234);
  REQUIRE(resumed.entries().size() == 2);
  CHECK(resumed.entries()[1].step == 1234);
  CHECK(resumed.entries()[1].time == 0.1 / 3.0 * 1234.0);
  CHECK(resumed.entries()[1].file == "particles_00001234.h5");
  CHECK(resumed.entries()[1].count == static_cast<long>(expected_gids(comm.size, [](int r) { return 2 + r; }).size()));
  resumed.write(comm, p, 1500, 50.0);
  if (!comm.root()) return;
  const std::string xdmf = read_text(resumed.xdmf_path());
  CHECK(occurrences(xdmf, "<Grid Name=\"step_") == 3);
  CHECK(xdmf.find("particles_00002000.h5") == std::string::npos);
  CHECK(xdmf.find("particles_00001500.h5:/position") != std::string::npos);
}

TEST_CASE("snapshots include ranks that own no particles", "[snapshot]") {
  const Comm comm = Comm::world();
  const std::string dir = unique_dir(comm, "empty");
  RemoveOnExit cleanup{comm, dir};
  auto odd_ranks_empty = [](int rank) { return rank % 2 == 1 ? 0 : 4; };
  auto all_empty = [](int) { return 0; };

  SnapshotSeries series(dir, "particles");
  const std::string some = series.write(comm, make_store(comm.rank, odd_ranks_empty(comm.rank)), 1, 0.1);
  const std::string none = series.write(comm, make_store(comm.rank, 0), 2, 0.2);
  if (!comm.root()) return;

  check_h5(some, expected_gids(comm.size, odd_ranks_empty), 1, 0.1);
  check_h5(none, expected_gids(comm.size, all_empty), 2, 0.2);
  CHECK(read_text(series.xdmf_path()).find("NumberOfElements=\"0\"") != std::string::npos);
}

TEST_CASE("snapshot failures throw on every rank and name the path", "[snapshot]") {
  const Comm comm = Comm::world();
  const std::string dir = unique_dir(comm, "errors");
  RemoveOnExit cleanup{comm, dir};
  const ParticleStore p = make_store(comm.rank, 2);
  // A directory where the .h5 file should go makes H5Fcreate fail; a regular file where
  // the output folder should go makes creating the folder fail.
  const std::string blocked = dir + "/particles_00000003.h5";
  if (comm.root()) {
    fs::create_directories(blocked);
    std::ofstream(dir + "/plain_file") << "x";
  }
  comm.barrier();

  SnapshotSeries series(dir, "particles");
  CHECK_THROWS_WITH(series.write(comm, p, 3, 0.0), Catch::Matchers::Contains(blocked));
  SnapshotSeries nested(dir + "/plain_file/out", "particles");
  CHECK_THROWS_WITH(nested.write(comm, p, 3, 0.0), Catch::Matchers::Contains("plain_file/out"));
  // The series stays usable after a failure.
  CHECK(series.write(comm, p, 4, 0.0) == dir + "/particles_00000004.h5");
}

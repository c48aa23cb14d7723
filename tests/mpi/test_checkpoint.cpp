// Checkpoints under MPI (run at 1, 2 and 3 ranks): a restart on the same rank count
// continues bit for bit; on another rank count it restores the identical particle set and
// agrees macroscopically; damaged files are refused with a message naming the file and the
// problem; a signal to one rank stops all of them at the same step with a checkpoint.
// Contacts, bonds, walls (moving, servo-like) and per-particle temperatures are in the state.
// Collective calls come before any REQUIRE so a failing rank cannot strand the others.
#include <catch2/catch.hpp>

#include "sub_comm.hpp"
#include <hdf5.h>
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <tuple>

#include <fmt/format.h>

#include "core/cutter_profile.hpp"
#include "core/rng.hpp"
#include "io/checkpoint/checkpoint.hpp"
#include "io/checkpoint/checkpointer.hpp"
#include "io/checkpoint/stop_signal.hpp"
#include "io/log.hpp"
#include "scenarios/blocks/container.hpp"
#include "scenarios/cutting/cutter_set.hpp"

using namespace rockdem;
namespace fs = std::filesystem;

namespace {

using rockdem_test::SubComm;

// A folder unique to this test run (rank 0's pid, so every rank agrees), removed at the end.
struct TempDir {
  fs::path path;
  explicit TempDir(const char* tag) {
    const Comm w = Comm::world();
    long pid = static_cast<long>(getpid());
    MPI_Bcast(&pid, 1, MPI_LONG, 0, w.comm);
    path = fs::temp_directory_path() / fmt::format("rockdem_{}_{}", tag, pid);
    if (w.root()) fs::create_directories(path);
    w.barrier();
  }
  ~TempDir() {
    const Comm w = Comm::world();
    w.barrier();
    if (w.root()) fs::remove_all(path);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
};

const Vec3 kSize(0.012, 0.012, 0.012);  // cylinder: diameter, diameter, height

EngineSettings settings() {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 2e5;
  s.contact.ks = 1e5;
  s.contact.fric = 0.4;
  s.motion.gravity = Vec3(0, 0, -9.81);
  s.motion.local_damping = 0.1;
  s.dt = 0.0;  // automatic: the restored dt and the recomputation at the rebuild both matter
  s.skin = 1e-4;
  s.rebalance_every = 3;
  s.radius_hint = 0.55e-3;
  return s;
}

// A meshed square plate just above the bottom platen, spinning about z: the balls on the
// bottom roll across its triangles, so mesh history slots change anchors between saves.
MeshWall spinning_plate(int n) {
  const double h = 7e-3;
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back(Vec3(-h + 2.0 * h * i / n, -h + 2.0 * h * j / n, 0.0));
  const auto v = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      m.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  MeshWall w = MeshWall::make(std::move(m), fmt::format("plate {} x {}", n, n));
  w.position = Vec3(0, 0, 2e-5);
  w.angular_velocity = Vec3(0, 0, 20.0);
  return w;
}

// Engine with the cylinder's walls (top platen moving down, lateral wall shrinking), a
// spinning mesh plate and,
// unless `empty`, ~350 slightly overlapping particles with random velocities, spins and
// temperatures; every rank adds the gids with gid % size == rank.
std::unique_ptr<Engine> make_engine(const Comm& c, std::unique_ptr<Container>& box, bool empty, int mesh_cells = 6) {
  auto e = std::make_unique<Engine>(c, settings());
  box = std::make_unique<Container>(*e, Container::Shape::kCylinder, kSize, 0.3);
  e->set_domain(box->bounding_box(1.2e-3));
  std::get<PlaneWall>(e->walls()[box->top()].shape).velocity = Vec3(0, 0, -0.02);
  std::get<CylinderWall>(e->walls()[box->lateral()[0]].shape).radial_velocity = -0.005;
  e->walls()[box->bottom()].temperature = 350.0;
  e->walls().push_back(Wall::make("disc", spinning_plate(mesh_cells), 0.3));
  if (empty) return e;
  const double a = 1.0e-3;
  long g = 0;
  for (int k = 0; k < 11; ++k)
    for (int j = 0; j < 11; ++j)
      for (int i = 0; i < 11; ++i) {
        const Vec3 x(-5.5e-3 + a * (i + 0.5), -5.5e-3 + a * (j + 0.5), a * (k + 0.5));
        if (std::hypot(x.x(), x.y()) > 5.4e-3) continue;
        const long gid = g++;
        if (gid % c.size != c.rank) continue;
        const auto u = static_cast<std::uint64_t>(gid);
        const double r = 0.5 * a * (0.98 + 0.1 * rng::uniform(5, u, 1));
        const std::size_t q = e->particles().add_owned(gid, x, r, 2650.0);
        auto& p = e->particles();
        p.v[q] = 0.02 * Vec3(rng::uniform(5, u, 2) - 0.5, rng::uniform(5, u, 3) - 0.5, rng::uniform(5, u, 4) - 0.5);
        p.w[q] = 5.0 * Vec3(rng::uniform(5, u, 5) - 0.5, rng::uniform(5, u, 6) - 0.5, rng::uniform(5, u, 7) - 0.5);
        p.temp[q] = 290.0 + 20.0 * rng::uniform(5, u, 8);
        if (gid % 17 == 0) p.flags[q] |= kFixedTemperature;
      }
  return e;
}

BondParams strong_bonds() {
  BondParams b;
  b.theta = 0.5;
  b.gap = 5e-5;
  b.ten = 1e12;  // nothing breaks in these short runs
  b.coh = 1e12;
  b.seed = 11;
  return b;
}

// Every persistent field and every history entry and bond of every particle, gathered on
// all ranks and ordered by gid: a flat vector of doubles (integers bit-cast), compared bitwise.
std::vector<double> gather_state(const Engine& e) {
  const Comm& c = e.comm();
  const ParticleStore& p = e.particles();
  const ContactHistory h = e.current_history();
  std::vector<std::vector<double>> rows(p.n_owned);
  auto persist = [](const FieldInfo& f) { return f.persist; };
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    std::vector<double>& r = rows[i];
    pack_particle(p, i, persist, r);
    std::vector<std::array<double, 5>> ent;
    for (std::uint32_t k = h.offset[i]; k < h.offset[i + 1]; ++k) {
      const auto& en = h.entries[k];
      ent.push_back(
          {std::bit_cast<double>(en.partner), en.state.fs.x(), en.state.fs.y(), en.state.fs.z(), en.state.fn});
    }
    std::sort(ent.begin(), ent.end(), [](const auto& x, const auto& y) {
      return std::bit_cast<GlobalId>(x[0]) < std::bit_cast<GlobalId>(y[0]);
    });
    r.push_back(static_cast<double>(ent.size()));
    for (const auto& en : ent) r.insert(r.end(), en.begin(), en.end());
    std::vector<std::vector<double>> bonds;
    if (h.bond_offset.size() == h.offset.size())
      for (std::uint32_t k = h.bond_offset[i]; k < h.bond_offset[i + 1]; ++k) {
        const BondState& b = h.bonds[k].state;
        bonds.push_back({std::bit_cast<double>(h.bonds[k].partner), b.fs.x(), b.fs.y(), b.fs.z(), b.mt, b.mb.x(),
                         b.mb.y(), b.mb.z(), b.fn, b.radius, b.kn, b.ks, b.ten, b.coh, static_cast<double>(b.status)});
      }
    std::sort(bonds.begin(), bonds.end(), [](const auto& x, const auto& y) {
      return std::bit_cast<GlobalId>(x[0]) < std::bit_cast<GlobalId>(y[0]);
    });
    r.push_back(static_cast<double>(bonds.size()));
    for (const auto& b : bonds) r.insert(r.end(), b.begin(), b.end());
  }
  // Length-prefixed rows, gathered everywhere, then ordered by gid (the first value).
  std::vector<double> mine;
  for (const auto& r : rows) {
    mine.push_back(static_cast<double>(r.size()));
    mine.insert(mine.end(), r.begin(), r.end());
  }
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(c.size), displs(c.size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, c.comm);
  std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
  std::vector<double> all(static_cast<std::size_t>(displs.back() + counts.back()));
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, c.comm);
  std::vector<std::vector<double>> by_gid;
  for (std::size_t q = 0; q < all.size();) {
    const auto len = static_cast<std::size_t>(all[q]);
    by_gid.emplace_back(all.begin() + static_cast<long>(q) + 1, all.begin() + static_cast<long>(q + 1 + len));
    q += 1 + len;
  }
  std::sort(by_gid.begin(), by_gid.end(),
            [](const auto& x, const auto& y) { return std::bit_cast<GlobalId>(x[0]) < std::bit_cast<GlobalId>(y[0]); });
  std::vector<double> flat;
  for (const auto& r : by_gid) flat.insert(flat.end(), r.begin(), r.end());
  return flat;
}

// Wall state, clock and counters (the same on every rank).
std::vector<double> engine_state(const Engine& e) {
  std::vector<double> v{e.time(), e.dt(), static_cast<double>(e.step_index()),
                        static_cast<double>(e.counters().rebuilds)};
  for (const Wall& w : e.walls()) {
    std::visit(
        [&](const auto& s) {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, PlaneWall>)
            v.insert(v.end(), {s.point.x(), s.point.y(), s.point.z(), s.velocity.z()});
          else if constexpr (std::is_same_v<T, MeshWall>)
            v.insert(v.end(), {s.position.x(), s.position.y(), s.position.z(), s.orientation.w(), s.orientation.x(),
                               s.orientation.y(), s.orientation.z(), s.velocity.z(), s.angular_velocity.y()});
          else
            v.insert(v.end(), {s.radius, s.radial_velocity});
        },
        w.shape);
    v.insert(v.end(), {w.force.x(), w.force.y(), w.force.z(), w.normal_force, static_cast<double>(w.contacts),
                       w.stiffness_sum, w.fric, w.temperature.value_or(-1.0)});
  }
  return v;
}

bool bitwise_equal(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

struct Macro {
  long particles, contacts, bonds;
  double kinetic, mean_z, top_force;
};

Macro macro(Engine& e) {
  const GlobalStats g = e.stats();
  double z = 0.0;
  for (std::size_t i = 0; i < e.particles().n_owned; ++i) z += e.particles().x[i].z();
  z = e.comm().sum(z) / static_cast<double>(g.particles);
  return {g.particles, g.contacts, g.bonds, g.kinetic, z, e.walls()[1].normal_force};
}

CheckpointMeta meta_of(const std::string& config = "[run]\nscenario = \"test\"\n") {
  CheckpointMeta m;
  m.scenario = "test";
  m.config_toml = config;
  m.seed = 42;
  m.state.set("test.phase", 2.0);
  m.state.set("test.steps_done", 17.0);
  m.journal = R"({"finished": {"genesis1": {"scale0": 0.5}}, "current": {"stage": "test0"}})";
  return m;
}

// A bonded, moving specimen after `steps` steps, ready to be checkpointed.
std::unique_ptr<Engine> running_engine(const Comm& c, std::unique_ptr<Container>& box, int steps) {
  auto e = make_engine(c, box, false);
  e->initialize();
  e->run(10);
  e->install_bonds(strong_bonds());
  e->run(steps);
  return e;
}

// The outcome of restoring `path` on `c` in a fresh engine: empty string on success.
std::string try_restore(const Comm& c, const std::string& path, std::vector<double>* state = nullptr) {
  std::unique_ptr<Container> box;
  auto e = make_engine(c, box, true);
  try {
    restore_checkpoint(*e, path);
  } catch (const CheckpointError& ex) {
    return ex.what();
  }
  if (state) *state = gather_state(*e);
  return {};
}

void copy_file(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

void flip_byte(const std::string& path, std::uint64_t offset, unsigned char mask = 0x10) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char ch = 0;
  f.read(&ch, 1);
  ch = static_cast<char>(ch ^ mask);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&ch, 1);
}

}  // namespace

TEST_CASE("a restart on the same rank count continues bit for bit", "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_same");
  const std::string path = dir.file(checkpoint_file_name(50));
  // Run A: 50 steps, checkpoint, 60 more.
  std::unique_ptr<Container> box_a;
  auto a = running_engine(w, box_a, 40);
  const std::vector<double> at_write = gather_state(*a);
  const CheckpointWriteReport rep = write_checkpoint(*a, meta_of(), path);
  a->run(60);
  const std::vector<double> final_a = gather_state(*a);
  const std::vector<double> engine_a = engine_state(*a);
  const Macro ma = macro(*a);
  // Run B: restore, 60 steps.
  std::unique_ptr<Container> box_b;
  auto b = make_engine(w, box_b, true);
  const RestoreReport rr = restore_checkpoint(*b, path);
  const std::vector<double> restored = gather_state(*b);
  b->run(60);
  const std::vector<double> final_b = gather_state(*b);
  const std::vector<double> engine_b = engine_state(*b);
  const Macro mb = macro(*b);

  CHECK(fs::exists(path));
  CHECK_FALSE(fs::exists(path + ".tmp"));
  CHECK(rep.bytes > 0);
  CHECK(rr.step == 50);
  CHECK(rr.same_partition);
  CHECK(rr.meta.seed == 42);
  CHECK(rr.meta.scenario == "test");
  CHECK(rr.meta.state.get("test.steps_done") == 17.0);
  CHECK(rr.meta.journal == meta_of().journal);
  CHECK(read_checkpoint_summary(w, path, false).journal == meta_of().journal);
  CHECK(ma.bonds > 0);  // bonds, contacts and wall contacts are all part of the state
  CHECK(ma.contacts > 0);
  CHECK(bitwise_equal(at_write, restored));
  CHECK(bitwise_equal(final_a, final_b));
  CHECK(bitwise_equal(engine_a, engine_b));
  CHECK(ma.bonds == mb.bonds);
}

TEST_CASE("a rolling cutter's pose, spin, load and force servo survive a checkpoint", "[mpi][checkpoint][cutting]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_cutter");
  const std::string path = dir.file(checkpoint_file_name(70));
  CutterProfile prof;
  prof.diameter = 0.008;
  prof.tip_width = 0.001;
  prof.total_width = 0.003;
  prof.ring_height = 0.002;
  prof.edge_radius = 0.0002;
  prof.segments_around = 48;
  prof.segments_across = 9;
  LinearTrack track;  // the rim 0.5 mm into the top layer of balls, rolling along +x
  track.radius = 0.004;
  track.speed = 0.5;
  track.start = Vec3(-0.004, 0.0, 0.0105 + track.radius);
  const MeshWall disc = MeshWall::make(make_cutter_mesh(prof), describe(prof));
  const ServoParams servo{1.0, 0.2, 0.05};  // a target the balls do not reach: the servo moves
  // Run A: 60 steps of the cut, a checkpoint (the servo's state beside it, as the scenario keeps
  // it in its journal), 20 more.
  std::unique_ptr<Container> box_a;
  auto a = running_engine(w, box_a, 10);
  CutterSet cut_a(*a, disc, {track}, 0.3, std::nullopt);
  const double t0 = a->time();
  std::vector<ScopedHook> hooks_a;
  hooks_a.emplace_back(*a, HookPoint::kBeforeStep, "drive", cut_a.drive_hook(t0));
  hooks_a.emplace_back(*a, HookPoint::kAfterForces, "servo", cut_a.force_servo_hook(servo));
  a->run(60);
  write_checkpoint(*a, meta_of(), path);
  const CutterSet::ServoState servo_state = cut_a.servo_state();
  const Wall saved = a->walls()[cut_a.wall(0)];
  a->run(20);
  // Run B: a fresh engine with the same walls, restored.
  std::unique_ptr<Container> box_b;
  auto b = make_engine(w, box_b, true);
  CutterSet cut_b(*b, disc, {track}, 0.3, std::nullopt);
  restore_checkpoint(*b, path);
  cut_b.set_servo_state(servo_state);
  const Wall restored = b->walls()[cut_b.wall(0)];
  std::vector<ScopedHook> hooks_b;
  hooks_b.emplace_back(*b, HookPoint::kBeforeStep, "drive", cut_b.drive_hook(t0));
  hooks_b.emplace_back(*b, HookPoint::kAfterForces, "servo", cut_b.force_servo_hook(servo));
  b->run(20);
  const MeshWall& ms = std::get<MeshWall>(saved.shape);
  const MeshWall& mr = std::get<MeshWall>(restored.shape);
  CHECK(saved.contacts > 0);
  CHECK(servo_state.height[0] != 0.0);
  CHECK(cut_b.height_offset(0) == cut_a.height_offset(0));
  CHECK(mr.position == ms.position);
  CHECK(mr.orientation.coeffs() == ms.orientation.coeffs());
  CHECK(mr.velocity == ms.velocity);
  CHECK(mr.angular_velocity == ms.angular_velocity);
  CHECK(mr.angular_velocity == Vec3(0.0, track.speed / track.radius, 0.0));  // rolling without slip
  CHECK(restored.force == saved.force);
  CHECK(restored.moment == saved.moment);
  CHECK(restored.contacts == saved.contacts);
  // On the same rank count the continuation is the same to the bit, cutter and balls.
  const Wall& end_a = a->walls()[cut_a.wall(0)];
  const Wall& end_b = b->walls()[cut_b.wall(0)];
  CHECK(std::get<MeshWall>(end_b.shape).position == std::get<MeshWall>(end_a.shape).position);
  CHECK(end_b.force == end_a.force);
  CHECK(bitwise_equal(gather_state(*a), gather_state(*b)));
  CHECK_THROWS_AS(cut_b.set_servo_state({{0.0, 0.0}, {0.0, 0.0}}), std::invalid_argument);
}

TEST_CASE("a restart with another mesh is refused, naming the wall and both meshes", "[mpi][checkpoint][mesh]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_mesh");
  const std::string path = dir.file(checkpoint_file_name(30));
  std::unique_ptr<Container> box_a;
  auto a = running_engine(w, box_a, 20);
  REQUIRE(a->walls().back().contacts > 0);  // the plate carries balls, so it has history
  write_checkpoint(*a, meta_of(), path);
  std::unique_ptr<Container> box_b;
  auto b = make_engine(w, box_b, true, 5);
  CHECK_THROWS_WITH(restore_checkpoint(*b, path), Catch::Matchers::Contains("mesh wall") &&
                                                      Catch::Matchers::Contains("plate 6 x 6") &&
                                                      Catch::Matchers::Contains("plate 5 x 5"));
}

TEST_CASE("a restart on another rank count has the same particles and agrees macroscopically", "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  if (w.size == 1) return;  // needs two rank counts
  TempDir dir("ckpt_ranks");
  // Written on all ranks, read on 1; written on 1, read on all ranks.
  for (const auto& [writers, readers] : {std::pair{w.size, 1}, std::pair{1, w.size}}) {
    const std::string path = dir.file(fmt::format("w{}_r{}.h5", writers, readers));
    std::vector<double> saved, restored;
    Macro ma{}, mb{};
    bool repartitioned = false;
    {
      SubComm sc(writers);
      if (sc.active) {
        std::unique_ptr<Container> box;
        auto a = running_engine(sc.comm, box, 40);
        saved = gather_state(*a);
        write_checkpoint(*a, meta_of(), path);
        a->run(80);
        ma = macro(*a);
      }
      w.barrier();
    }
    {
      SubComm sc(readers);
      if (sc.active) {
        std::unique_ptr<Container> box;
        auto b = make_engine(sc.comm, box, true);
        const RestoreReport rr = restore_checkpoint(*b, path);
        repartitioned = !rr.same_partition;
        restored = gather_state(*b);
        b->run(80);
        mb = macro(*b);
      }
      w.barrier();
    }
    if (w.root()) {
      INFO("written on " << writers << " ranks, read on " << readers);
      CHECK(repartitioned);
      // The restored particle set is exactly the saved one: every field, contact and bond.
      CHECK(bitwise_equal(saved, restored));
      // Then only the order of floating-point sums differs: 80 steps later the specimens
      // agree to round-off (the engine test shows 1e-12 m over 300 steps).
      CHECK(ma.particles == mb.particles);
      CHECK(ma.bonds == mb.bonds);
      CHECK(std::abs(ma.contacts - mb.contacts) <= 2);
      CHECK(mb.kinetic == Approx(ma.kinetic).epsilon(1e-6));
      CHECK(mb.mean_z == Approx(ma.mean_z).epsilon(1e-9));
      CHECK(mb.top_force == Approx(ma.top_force).epsilon(1e-6));
    }
  }
}

TEST_CASE("damaged, foreign and mismatched checkpoints are refused with the file and the problem",
          "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_bad");
  const std::string good = dir.file("good.h5");
  std::unique_ptr<Container> box;
  auto a = running_engine(w, box, 20);
  write_checkpoint(*a, meta_of(), good);
  const std::vector<double> original = gather_state(*a);
  const CheckpointSummary sum = read_checkpoint_summary(w, good, true);
  CHECK(sum.verified);
  CHECK(sum.step == 30);
  CHECK(sum.particles > 300);
  std::uint64_t pos_offset = 0, pos_bytes = 0;
  for (const auto& d : sum.datasets)
    if (d.name == "/particles/position") {
      pos_offset = d.offset;
      pos_bytes = d.dims[0] * 3 * 8;
    }
  REQUIRE(pos_offset > 0);

  const std::string truncated = dir.file("truncated.h5"), flipped = dir.file("flipped.h5"),
                    layout = dir.file("layout.h5"), foreign = dir.file("foreign.h5"), missing = dir.file("none.h5");
  if (w.root()) {
    copy_file(good, truncated);
    fs::resize_file(truncated, fs::file_size(good) / 2);
    copy_file(good, flipped);
    flip_byte(flipped, pos_offset + pos_bytes / 2);
    copy_file(good, layout);
    {
      hid_t f = H5Fopen(layout.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      hid_t at = H5Aopen(f, "layout_version", H5P_DEFAULT);
      const int v = 999;
      H5Awrite(at, H5T_NATIVE_INT, &v);
      H5Aclose(at);
      H5Fclose(f);
    }
    {
      hid_t f = H5Fcreate(foreign.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
      H5Fclose(f);
    }
  }
  w.barrier();
  const std::string e_trunc = try_restore(w, truncated);
  const std::string e_flip = try_restore(w, flipped);
  const std::string e_layout = try_restore(w, layout);
  const std::string e_foreign = try_restore(w, foreign);
  const std::string e_missing = try_restore(w, missing);
  std::string e_info_flip;
  try {
    read_checkpoint_summary(w, flipped, true);
  } catch (const CheckpointError& ex) {
    e_info_flip = ex.what();
  }
  // Single-byte damage anywhere in the file: refused, or (a byte HDF5 never reads) harmless.
  const std::uint64_t size = fs::file_size(good);
  int refused = 0, harmless = 0, wrong = 0;
  for (int k = 0; k < 24; ++k) {
    const std::string f = dir.file(fmt::format("flip{}.h5", k));
    const std::uint64_t off = 1 + (size - 2) * static_cast<std::uint64_t>(k) / 23;
    if (w.root()) {
      copy_file(good, f);
      flip_byte(f, off, 0x01);
    }
    w.barrier();
    std::vector<double> st;
    const std::string err = try_restore(w, f, &st);
    if (!err.empty())
      ++refused;
    else if (bitwise_equal(st, original))
      ++harmless;
    else
      ++wrong;
  }
  using Catch::Matchers::Contains;
  INFO(e_trunc);
  CHECK_THAT(e_trunc, Contains(truncated) && Contains("truncated"));
  INFO(e_flip);
  CHECK_THAT(e_flip, Contains(flipped) && Contains("checksum mismatch in /particles/position"));
  CHECK_THAT(e_info_flip, Contains("checksum mismatch in /particles/position"));
  CHECK_THAT(e_layout, Contains(layout) && Contains("layout version 999") &&
                           Contains(fmt::format("reads layout version {}", kCheckpointLayoutVersion)));
  CHECK_THAT(e_foreign, Contains(foreign) && Contains("not a rockdem checkpoint"));
  CHECK_THAT(e_missing, Contains(missing) && Contains("no such file"));
  CHECK(wrong == 0);
  CHECK(refused >= 20);
  INFO("refused " << refused << ", harmless " << harmless);
}

TEST_CASE("a restart refuses a conflicting configuration and accepts the documented overrides", "[mpi][checkpoint]") {
  const std::string saved =
      "[run]\nscenario = \"pack\"\noutput = \"out/a\"\nseed = 1\n[contact]\nfric = 0.5\n[pack]\n"
      "servo_steps_max = 100\nstress = 1e5\n[output]\nevery = 100\n[checkpoint]\nevery_steps = 10\n";
  // Run length, output cadence, output folder and checkpoint policy may change.
  CHECK_NOTHROW(check_restart_config("c.h5", saved,
                                     "[run]\nscenario = \"pack\"\noutput = \"out/b\"\nseed = 1\n[contact]\nfric = 0.5\n"
                                     "[pack]\nservo_steps_max = 900\nstress = 1e5\n[output]\nevery = 7\n"
                                     "snapshot_every = 3\n"));
  // Physics may not.
  std::string msg;
  try {
    check_restart_config("c.h5", saved,
                         "[run]\nscenario = \"pack\"\noutput = \"out/a\"\nseed = 2\n[contact]\nfric = 0.3\n[pack]\n"
                         "servo_steps_max = 100\n[output]\nevery = 100\n[motion]\nlocal_damping = 0.7\n");
  } catch (const CheckpointError& e) {
    msg = e.what();
  }
  using Catch::Matchers::Contains;
  INFO(msg);
  CHECK_THAT(msg, Contains("checkpoint c.h5: the configuration conflicts"));
  CHECK_THAT(msg, Contains("contact.fric: 0.5 in the checkpoint, 0.3 now"));
  CHECK_THAT(msg, Contains("run.seed: 1 in the checkpoint, 2 now"));
  CHECK_THAT(msg, Contains("pack.stress: 100000 in the checkpoint, not used by this run"));
  CHECK_THAT(msg, Contains("motion.local_damping: not in the checkpoint's configuration, 0.7 now"));
  CHECK(restart_key_overridable("output.every"));
  CHECK(restart_key_overridable("checkpoint.keep"));
  CHECK_FALSE(restart_key_overridable("outputs.every"));
  CHECK_FALSE(restart_key_overridable("pack.stage_steps"));
}

TEST_CASE("a signal to one rank stops every rank at the same step with a loadable checkpoint", "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_signal");
  CheckpointSettings s;
  s.dir = dir.file("ck");
  s.poll_every = 10;
  s.every_steps = 20;
  s.keep = 2;
  install_stop_signal_handlers();
  clear_stop_signal();
  log::set_quiet(true);  // the checkpoint lines would print on every rank
  std::unique_ptr<Container> box;
  auto e = make_engine(w, box, false);
  e->initialize();
  Checkpointer ck(w, s, meta_of());
  ck.start(*e);
  long stopped_at = -1;
  for (int k = 0; k < 200; ++k) {
    e->step();
    // Only the last rank is signalled, mid-way between two polls.
    if (e->step_index() == 57 && w.rank == w.size - 1) std::raise(SIGTERM);
    ScenarioState st;
    st.set("k", k);
    if (ck.maybe_write(*e, [&] { return st; })) {
      stopped_at = e->step_index();
      break;
    }
  }
  clear_stop_signal();
  log::set_quiet(false);
  const long first = w.max(stopped_at), last = -w.max(-stopped_at);
  const auto files = list_checkpoints(s.dir);
  std::vector<double> st_run = gather_state(*e), st_file;
  const std::string err = try_restore(w, ck.last_path(), &st_file);
  CHECK(stopped_at == 60);
  CHECK(first == last);
  CHECK(ck.stop() == Checkpointer::Stop::kSignal);
  CHECK(ck.stop_reason() == "SIGTERM");
  CHECK(err.empty());
  CHECK(bitwise_equal(st_run, st_file));
  // keep = 2: of the checkpoints at 20, 40 and 60 the last two remain.
  REQUIRE(files.size() == 2);
  CHECK(files[0].first == 40);
  CHECK(files[1].first == 60);
}

TEST_CASE("checkpoints are written by steps and by simulated time", "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_every");
  std::unique_ptr<Container> box;
  auto e = make_engine(w, box, false);
  e->set_timestep(1e-7);
  e->initialize();
  CheckpointSettings s;
  s.dir = dir.file("ck");
  s.every_sim_seconds = 2.5e-6;  // every 25 steps of 1e-7 s
  s.keep = 10;
  Checkpointer ck(w, s, meta_of());
  ck.start(*e);
  log::set_quiet(true);
  for (int k = 0; k < 100; ++k) {
    e->step();
    ck.maybe_write(*e, [] { return ScenarioState{}; });
  }
  log::set_quiet(false);
  const auto files = list_checkpoints(s.dir);
  std::vector<long> steps;
  for (const auto& f : files) steps.push_back(f.first);
  // floor(t / 2.5e-6) steps up at t = 25, 50, 75, 100 steps (to within round-off of the sum of dt).
  CHECK(ck.writes() == 4);
  REQUIRE(steps.size() == 4);
  for (int k = 0; k < 4; ++k) CHECK(std::abs(steps[k] - 25 * (k + 1)) <= 1);
}

TEST_CASE("the wall-time budget stops the run with a checkpoint; wall-clock checkpoints are agreed on",
          "[mpi][checkpoint]") {
  const Comm w = Comm::world();
  TempDir dir("ckpt_wall");
  std::unique_ptr<Container> box;
  auto e = make_engine(w, box, false);
  e->initialize();
  log::set_quiet(true);
  {
    // A budget that is spent at once: the first poll (step 5) stops the run.
    CheckpointSettings s;
    s.dir = dir.file("budget");
    s.poll_every = 5;
    s.walltime_minutes = 1e-9;
    Checkpointer ck(w, s, meta_of());
    ck.start(*e);
    long stopped_at = -1;
    for (int k = 0; k < 50 && stopped_at < 0; ++k) {
      e->step();
      if (ck.maybe_write(*e, [] { return ScenarioState{}; })) stopped_at = e->step_index();
    }
    CHECK(stopped_at == 5);
    CHECK(ck.stop() == Checkpointer::Stop::kWalltime);
    CHECK(list_checkpoints(s.dir).size() == 1);
  }
  {
    // Every (tiny) wall-clock interval: a checkpoint at every poll (every 4 calls), at the same
    // steps on all ranks.
    CheckpointSettings s;
    s.dir = dir.file("clock");
    s.poll_every = 4;
    s.every_minutes = 1e-9;
    s.keep = 100;
    Checkpointer ck(w, s, meta_of());
    ck.start(*e);
    const long k0 = e->step_index();
    for (int k = 0; k < 12; ++k) {
      e->step();
      CHECK_FALSE(ck.maybe_write(*e, [] { return ScenarioState{}; }));
    }
    std::vector<long> steps;
    for (const auto& f : list_checkpoints(s.dir)) steps.push_back(f.first);
    CHECK(steps == std::vector<long>{k0 + 4, k0 + 8, k0 + 12});
  }
  log::set_quiet(false);
}

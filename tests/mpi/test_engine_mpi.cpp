// Engine under MPI: ownership, conservation across migration and repartition, and the
// same physics on any rank count. Rank-count comparisons run inside one mpiexec by
// splitting MPI_COMM_WORLD: the first k ranks form a communicator of size k.
#include <catch2/catch.hpp>

#include "jittered_lattice.hpp"
#include "sub_comm.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "core/rng.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/container.hpp"

using namespace rockdem;

namespace {

using rockdem_test::SubComm;

// Every owned gid of every rank, gathered on all ranks and sorted.
std::vector<long> all_gids(const Comm& c, const ParticleStore& p) {
  std::vector<long> mine(p.gid.begin(), p.gid.begin() + static_cast<long>(p.n_owned));
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(c.size), displs(c.size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, c.comm);
  std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
  std::vector<long> all(static_cast<std::size_t>(displs.back() + counts.back()));
  MPI_Allgatherv(mine.data(), n, MPI_LONG, all.data(), counts.data(), displs.data(), MPI_LONG, c.comm);
  std::sort(all.begin(), all.end());
  return all;
}

// A dense random packing in a box: particles on a jittered lattice, slightly overlapping,
// so contacts exist from the first step. Every rank adds gid % size == rank.
EngineSettings dense_settings() {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1e6;
  s.contact.ks = 2.0 / 7.0 * 1e6;
  s.contact.fric = 0.5;
  s.motion.gravity = Vec3(0, 0, -9.81);
  s.dt = 1e-7;
  s.skin = 1e-4;
  s.rebalance_every = 5;
  return s;
}

void fill_lattice(Engine& e, int n_side, double a) {
  // Stream 3, with a small random velocity per particle from keys 5-7 of the same stream.
  rockdem_test::for_each_lattice_site(
      e.comm(), n_side, a,
      [&](long g, const Vec3& x, double r, int) {
        const auto u = static_cast<std::uint64_t>(g);
        const std::size_t idx = e.particles().add_owned(g, x, r, 2650.0);
        e.particles().v[idx] = 0.01 * Vec3(rng::uniform(3, u, 5) - 0.5, rng::uniform(3, u, 6) - 0.5,
                                           rng::uniform(3, u, 7) - 0.5);
      },
      3);
}

void add_box_walls(Engine& e, double L) {
  e.walls().push_back(Wall::make("zlo", PlaneWall{Vec3::Zero(), Vec3::UnitZ(), Vec3::Zero()}, 0.5));
  e.walls().push_back(Wall::make("zhi", PlaneWall{Vec3(0, 0, L), -Vec3::UnitZ(), Vec3::Zero()}, 0.5));
  e.walls().push_back(Wall::make("xlo", PlaneWall{Vec3::Zero(), Vec3::UnitX(), Vec3::Zero()}, 0.5));
  e.walls().push_back(Wall::make("xhi", PlaneWall{Vec3(L, 0, 0), -Vec3::UnitX(), Vec3::Zero()}, 0.5));
  e.walls().push_back(Wall::make("ylo", PlaneWall{Vec3::Zero(), Vec3::UnitY(), Vec3::Zero()}, 0.5));
  e.walls().push_back(Wall::make("yhi", PlaneWall{Vec3(0, L, 0), -Vec3::UnitY(), Vec3::Zero()}, 0.5));
}

}  // namespace

TEST_CASE("every global id is owned exactly once after migration and repartition", "[mpi][engine]") {
  const Comm w = Comm::world();
  const int n_side = 12;
  const double a = 1.3e-3, L = n_side * a;
  EngineSettings s = dense_settings();
  s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
  Engine e(w, s);
  add_box_walls(e, L);
  fill_lattice(e, n_side, a);
  e.initialize();
  const long n = n_side * n_side * n_side;
  std::vector<long> expect(static_cast<std::size_t>(n));
  std::iota(expect.begin(), expect.end(), 0L);
  CHECK(all_gids(w, e.particles()) == expect);
  // Move every particle by a rigid shift across the box so that most change owner, then rebuild.
  for (int round = 0; round < 3; ++round) {
    for (std::size_t i = 0; i < e.particles().n_owned; ++i) e.particles().x[i].x() += 0.3 * L * (round % 2 ? -1 : 1);
    e.request_rebuild();
    e.step();
    CHECK(all_gids(w, e.particles()) == expect);
    e.repartition();
    e.step();
    CHECK(all_gids(w, e.particles()) == expect);
    CHECK(w.sum(static_cast<long>(e.particles().n_owned)) == n);
  }
  // Ghosts are copies of particles owned elsewhere: none of them is owned here.
  const auto& p = e.particles();
  std::vector<long> owned(p.gid.begin(), p.gid.begin() + static_cast<long>(p.n_owned));
  std::sort(owned.begin(), owned.end());
  for (std::size_t g = p.n_owned; g < p.size(); ++g)
    CHECK_FALSE(std::binary_search(owned.begin(), owned.end(), p.gid[g]));
}

TEST_CASE("a dense packing evolves the same on 1 rank and on all ranks", "[mpi][engine]") {
  // 300 steps of a dense, sheared granular packing. Only the order of floating-point sums
  // differs between rank counts (contacts are computed once, by the lower-gid owner, in
  // any decomposition), so trajectories agree to round-off amplified over 300 steps:
  // 1e-12 m is ~1e-9 of a radius, far below any physical effect, and far above round-off.
  const Comm w = Comm::world();
  const int n_side = 10;
  const double a = 1.3e-3, L = n_side * a;
  std::map<int, std::vector<double>> state;  // rank count -> positions sorted by gid
  for (int k : {1, w.size}) {
    SubComm sc(k);
    if (sc.active) {
      EngineSettings s = dense_settings();
      s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
      Engine e(sc.comm, s);
      add_box_walls(e, L);
      fill_lattice(e, n_side, a);
      e.initialize();
      e.run(300);
      const auto& p = e.particles();
      std::vector<double> mine;
      for (std::size_t i = 0; i < p.n_owned; ++i) {
        mine.push_back(static_cast<double>(p.gid[i]));
        for (int d = 0; d < 3; ++d) mine.push_back(p.x[i][d]);
      }
      int n = static_cast<int>(mine.size());
      std::vector<int> counts(sc.comm.size), displs(sc.comm.size);
      MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, sc.comm.comm);
      std::exclusive_scan(counts.begin(), counts.end(), displs.begin(), 0);
      std::vector<double> all(static_cast<std::size_t>(displs.back() + counts.back()));
      MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, sc.comm.comm);
      std::vector<double> sorted(all.size() / 4 * 3);
      for (std::size_t q = 0; q < all.size() / 4; ++q) {
        const auto gid = static_cast<std::size_t>(all[4 * q]);
        for (int d = 0; d < 3; ++d) sorted[3 * gid + d] = all[4 * q + 1 + d];
      }
      if (sc.comm.rank == 0) state[k] = sorted;
      CHECK(e.counters().dangerous == 0);
    }
    w.barrier();
  }
  if (w.rank == 0) {
    const auto& s1 = state[1];
    const auto& sn = state[w.size];
    REQUIRE(s1.size() == sn.size());
    double worst = 0.0, moved = 0.0;
    for (std::size_t q = 0; q < s1.size(); ++q) worst = std::max(worst, std::abs(s1[q] - sn[q]));
    CHECK(worst < 1e-12);
    (void)moved;
  }
}

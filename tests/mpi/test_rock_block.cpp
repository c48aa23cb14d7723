// The cutting scenario's rock block on any rank count: the height of its free surface, which
// a ball lying loose on top must not lift, and the fixed base layer.
#include <catch2/catch.hpp>

#include <algorithm>

#include "jittered_lattice.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/container.hpp"
#include "scenarios/cutting/rock_block.hpp"

using namespace rockdem;

namespace {

constexpr int kN = 8;                 // lattice sites per side
constexpr double kA = 4.0e-3;         // spacing [m]
constexpr double kL = kN * kA;        // box side [m]
constexpr long kLooseGid = 9999;      // a ball dropped on the surface
constexpr double kLooseZ = 1.5 * kL;  // its centre [m]

EngineSettings block_settings() {
  EngineSettings s;
  s.contact.emod = 1e8;
  s.skin = 0.1 * kA;
  s.radius_hint = 0.6 * kA;
  return s;
}

// Adds the lattice (box corner at (-L/2, -L/2, 0); the box is twice as tall, its upper half
// empty), and on rank 0 one ball lying loose far above the top layer when `loose`.
void fill(Engine& e, bool loose) {
  const Vec3 shift(-0.5 * kL, -0.5 * kL, 0.0);
  rockdem_test::for_each_lattice_site(e.comm(), kN, kA, [&](long g, Vec3 x, double r, int) {
    e.particles().add_owned(g, x + shift, r, 2650.0);
  });
  if (loose && e.comm().rank == 0)
    e.particles().add_owned(kLooseGid, Vec3(0.1 * kA, 0.2 * kA, kLooseZ), 0.5 * kA, 2650.0);
}

// The range of the top layer's ball tops, over every site.
std::pair<double, double> top_layer_range() {
  double lo = 1e300, hi = -1e300;
  rockdem_test::for_each_lattice_site(Comm{}, kN, kA, [&](long, Vec3 x, double r, int k) {
    if (k != kN - 1) return;
    lo = std::min(lo, x.z() + r);
    hi = std::max(hi, x.z() + r);
  });
  return {lo, hi};
}

long sites_touching_base() {
  long n = 0;
  rockdem_test::for_each_lattice_site(Comm{}, kN, kA, [&](long, Vec3 x, double r, int) { n += x.z() - r <= 0.0; });
  return n;
}

}  // namespace

TEST_CASE("the block's surface is the top layer's, whatever lies loose on it", "[mpi][cutting]") {
  const auto [lo, hi] = top_layer_range();
  for (const bool loose : {false, true}) {
    Engine e(Comm::world(), block_settings());
    Container box(e, Container::Shape::kBox, Vec3(kL, kL, 2.0 * kL), 0.0);
    e.set_domain(box.bounding_box(1e-3));
    fill(e, loose);
    e.initialize();
    RockBlock block(e, box);
    const double s = block.surface_height();
    INFO("loose ball: " << loose << ", surface " << s << ", top layer " << lo << " - " << hi);
    CHECK(s >= lo);
    CHECK(s <= hi);
  }
  // The highest ball top, which the loose ball sets, is far outside that range.
  CHECK(kLooseZ + 0.5 * kA > hi + kA);
}

TEST_CASE("the block's base layer is held still, the same balls on any rank count", "[mpi][cutting]") {
  Engine e(Comm::world(), block_settings());
  Container box(e, Container::Shape::kBox, Vec3(kL, kL, kL), 0.0);
  e.set_domain(box.bounding_box(1e-3));
  fill(e, false);
  e.initialize();
  RockBlock block(e, box);
  const long expected = sites_touching_base();
  REQUIRE(expected > 0);
  CHECK(block.fix_base_layer() == expected);
  // They stay where they are while the rest is pushed down onto them.
  ParticleStore& p = e.particles();
  std::vector<std::pair<long, Vec3>> fixed;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.flags[i] & kFixedVelocity)
      fixed.emplace_back(p.gid[i], p.x[i]);
    else
      p.v[i] = Vec3(0.0, 0.0, -0.01);
  }
  e.run(200);
  double moved = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (const auto& [g, x] : fixed)
      if (g == p.gid[i]) moved = std::max(moved, (p.x[i] - x).norm());
  CHECK(e.comm().max(moved) == 0.0);
  CHECK(e.comm().sum(static_cast<long>(fixed.size())) == expected);
}

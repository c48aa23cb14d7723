// Which pairs get a bond at installation (core/bond_install.hpp): the absolute gap and the
// relative one, bond.install_gap_ratio (gap <= ratio (R1 + R2), the W2 rule), with pairs just
// inside and just outside the limit; and Engine::install_bonds seeing every such pair even
// when it lies beyond the skin or the particles moved since the last build.
#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <utility>

#include "core/bond_install.hpp"
#include "core/neighbor_build.hpp"
#include "io/config.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/material_config.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

namespace {

constexpr double kRho = 2650.0;
using Bonded = std::set<std::pair<GlobalId, GlobalId>>;

// Pair k is gids (2k, 2k+1) on the x axis at gap gaps[k]; pairs 10 mm apart so only
// partners are listed.
struct PairSpec {
  double r1, r2, gap;
};
ParticleStore pairs_on_a_line(const std::vector<PairSpec>& specs) {
  ParticleStore p;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const double y = 10e-3 * static_cast<double>(k);
    const PairSpec& s = specs[k];
    p.add_owned(static_cast<GlobalId>(2 * k), Vec3(0, y, 0), s.r1, kRho);
    p.add_owned(static_cast<GlobalId>(2 * k + 1), Vec3(s.r1 + s.r2 + s.gap, y, 0), s.r2, kRho);
  }
  return p;
}

Bonded bonded_pairs(const ParticleStore& p, const PairList& pl) {
  Bonded out;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k)
      if (pl.bond[k] >= 0) out.emplace(p.gid[i], p.gid[pl.j[k]]);
  return out;
}

BondParams every_pair() {
  BondParams b;
  b.theta = 1.0;  // bonded fraction 1: the gap alone decides
  b.rsd = 0.0;
  return b;
}

}  // namespace

TEST_CASE("the relative install gap bonds pairs within ratio (R1 + R2), the absolute one within the gap",
          "[bond][install]") {
  const double ra = 0.5e-3, rb = 0.8e-3, ratio = 0.05;
  const double wide = ratio * (ra + rb), narrow = ratio * (ra + ra);  // 65 and 50 um
  const ParticleStore p = pairs_on_a_line({
      {ra, rb, wide * (1.0 - 1e-6)},    // (0, 1): just inside its limit
      {ra, rb, wide * (1.0 + 1e-6)},    // (2, 3): just outside
      {ra, rb, -1e-6},                  // (4, 5): touching
      {ra, ra, 0.5 * (wide + narrow)},  // (6, 7): 57.5 um, inside (0, 1)'s limit, outside its own
      {ra, ra, narrow * (1.0 - 1e-6)},  // (8, 9): just inside its smaller limit
  });
  PairList pl;
  const double skin = 1e-4;  // above every gap here: all five pairs are listed
  build_pair_list(p, skin, LinearContactParams{}, ContactHistory{}, pl);
  REQUIRE(pl.size() == 5);

  SECTION("relative") {
    BondParams b = every_pair();
    b.gap_ratio = ratio;
    CHECK(install_bonds(p, pl, b) == 3);
    CHECK(bonded_pairs(p, pl) == Bonded{{0, 1}, {4, 5}, {8, 9}});
    CHECK(install_reach(b, rb) == Approx(2.0 * ratio * rb));
  }
  SECTION("absolute") {
    BondParams b = every_pair();
    b.gap = 0.5 * (wide + narrow) * (1.0 + 1e-6);  // a single gap: (6, 7) in, (0, 1) and (2, 3) out
    CHECK(install_bonds(p, pl, b) == 3);
    CHECK(bonded_pairs(p, pl) == Bonded{{4, 5}, {6, 7}, {8, 9}});
  }
}

namespace {
EngineSettings quiet_settings(double skin) {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1e6;
  s.contact.ks = 1e6;
  s.motion.gravity = Vec3::Zero();
  s.skin = skin;
  s.dt = 1e-6;
  s.domain.lo = Vec3::Constant(-0.01);
  s.domain.hi = Vec3::Constant(0.01);
  return s;
}
}  // namespace

TEST_CASE("an install gap wider than the skin widens the skin and bonds the pair", "[bond][install]") {
  const double r = 0.5e-3, skin = 1e-4, gap = 1.5e-4;  // beyond the skin: not listed at the first build
  Engine e(Comm::world(), quiet_settings(skin));
  e.particles().add_owned(0, Vec3(0, 0, 0), r, kRho);
  e.particles().add_owned(1, Vec3(2 * r + gap, 0, 0), r, kRho);
  e.initialize();
  REQUIRE(e.pairs().size() == 0);
  BondParams b = every_pair();
  b.gap_ratio = 0.2;  // limit 0.2 x 1 mm = 200 um > gap
  CHECK(e.install_bonds(b) == 1);
  CHECK(e.settings().skin == Approx(skin + 0.2 * 2 * r));
  REQUIRE(e.pairs().size() == 1);
  CHECK(e.pairs().bond[0] >= 0);
  // The bond survives the following rebuilds (it is listed whatever its gap).
  e.request_rebuild();
  e.run(3);
  CHECK(e.stats().bonds == 1);
}

TEST_CASE("pairs that came within the install gap since the last build are bonded", "[bond][install]") {
  const double r = 0.5e-3, skin = 1e-4, gap0 = 1.3e-4, V = 0.1;  // dt = 1e-6 s: 0.1 um a step
  Engine e(Comm::world(), quiet_settings(skin));
  ParticleStore& p = e.particles();
  p.flags[p.add_owned(0, Vec3(0, 0, 0), r, kRho)] = kFixedVelocity;
  p.flags[p.add_owned(1, Vec3(2 * r + gap0, 0, 0), r, kRho)] = kFixedVelocity;
  e.initialize();
  REQUIRE(e.pairs().size() == 0);  // gap0 > skin
  for (std::size_t i = 0; i < p.n_owned; ++i) p.v[i] = Vec3(p.gid[i] == 0 ? V : -V, 0, 0);
  const long builds = e.counters().rebuilds;
  e.run(220);  // each ball travels 22 um < skin / 2: no rebuild, the lists still miss the pair
  REQUIRE(e.counters().rebuilds == builds);
  REQUIRE(e.pairs().size() == 0);
  BondParams b = every_pair();
  b.gap_ratio = 0.09;  // limit 90 um, the gap is now 86 um
  CHECK(e.install_bonds(b) == 1);
  CHECK(e.settings().skin == skin);  // the limit is inside the skin: only a fresh build
}

TEST_CASE("bond.install_gap_ratio is range-checked and exclusive of bond.install_gap", "[bond][config]") {
  Config too_big = Config::from_string("[bond]\ninstall_gap_ratio = 1.5\n", "case.toml");
  CHECK_THROWS_WITH(read_bond_params(too_big, 1), Contains("'bond.install_gap_ratio' = 1.5: must be < 1"));
  Config negative = Config::from_string("[bond]\ninstall_gap_ratio = -0.05\n", "case.toml");
  CHECK_THROWS_WITH(read_bond_params(negative, 1), Contains("'bond.install_gap_ratio' = -0.05: must be >= 0"));
  Config both = Config::from_string("[bond]\ninstall_gap = 1e-5\ninstall_gap_ratio = 0.05\n", "case.toml");
  CHECK_THROWS_WITH(read_bond_params(both, 1), Contains("not both"));
  Config ok = Config::from_string("[bond]\ninstall_gap_ratio = 0.05\n", "case.toml");
  CHECK(read_bond_params(ok, 1).install_gap(1e-3, 1e-3) == Approx(1e-4));
}

// The thermal effects under MPI (core/thermal_effects.hpp): a bonded jittered lattice heated
// uniformly to 900 C with the mineral mismatch, the quartz transition, the loss of cement and
// an irreversible damage law all on breaks the same bonds, loses the same cement, and ends
// with the same radii and mean bond force on 1, 2 and 3 ranks. Every draw is a function of
// gids, and ghosts draw their own, so no rank count takes another path.
#include <catch2/catch.hpp>

#include "jittered_lattice.hpp"
#include "sub_comm.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "parallel/engine.hpp"

using namespace rockdem;

namespace {

constexpr int kNSide = 8;
constexpr double kSpacing = 1.3e-3;

EngineSettings effect_settings() {
  EngineSettings s;
  // Soft linear springs against the lattice's initial overlaps; the bonds carry the thermal
  // forces. No local damping: its sign(v) switch would turn round-off into differences.
  s.contact.use_emod = false;
  s.contact.kn = 100.0;
  s.contact.ks = 100.0;
  s.contact.fric = 0.5;
  s.motion.local_damping = 0.0;
  s.skin = 1e-4;
  s.rebalance_every = 5;
  const double L = kNSide * kSpacing;
  s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
  s.thermal.expansion = s.thermal.bond_expansion = 5.6e-6;
  ThermalEffects& fx = s.thermal.effects;
  fx.minerals.enabled = true;
  fx.minerals.seed = 21;
  fx.minerals.per_mineral_expansion = true;
  fx.minerals.spread = 1.0;  // the literature mismatch
  fx.quartz.enabled = true;
  fx.cement.enabled = true;
  fx.cement.seed = 22;
  s.thermal_law = make_thermal_law("thermal_damage", {{"stiffness_rate", 4e-4}, {"strength_rate", 3e-4}});
  return s;
}

struct Outcome {
  long broken = 0, cement = 0, bonds = 0;
  double mean_force = 0.0;        // mean |Fbar_n| over the intact bonds [N]
  std::map<long, double> radius;  // by gid
};

Outcome heat_lattice(const Comm& c) {
  Engine e(c, effect_settings());
  rockdem_test::for_each_lattice_site(c, kNSide, kSpacing, [&](long g, Vec3 x, double r, int) {
    const std::size_t q = e.particles().add_owned(g, x, r, 2650.0);
    e.particles().temp[q] = 298.15;
  });
  e.initialize();
  BondParams bp;  // Table 2 strengths with their scatter, drawn by the pairs' gids
  bp.seed = 11;
  bp.gap = 2e-5;
  REQUIRE(e.install_bonds(bp) > 0);
  // 25 K increments, each followed by 100 steps. Measured on this lattice: uniform expansion
  // alone breaks 31 of the 731 bonds (the undamped ringing), the mismatch 60, with the quartz
  // transition 365, with the cement and the damage law too 434.
  for (int k = 1; k <= 35; ++k) {
    for (std::size_t i = 0; i < e.particles().n_owned; ++i) e.particles().temp[i] = 298.15 + 25.0 * k;
    e.apply_thermal_strains();
    e.run(100);
  }
  Outcome o;
  const GlobalStats gs = e.stats();
  o.broken = gs.broken_tension + gs.broken_shear;
  o.bonds = gs.bonds;
  o.cement = e.cement_lost();
  double sum = 0.0;
  for (const BondState& b : e.pairs().bonds) sum += std::abs(b.fn);  // intact bonds of this rank
  o.mean_force = e.comm().sum(sum) / static_cast<double>(o.bonds);
  const auto& p = e.particles();
  std::vector<double> mine;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    mine.push_back(static_cast<double>(p.gid[i]));
    mine.push_back(p.r[i]);
  }
  const std::vector<double> all = gather_to_root(e.comm(), mine);
  for (std::size_t k = 0; k + 1 < all.size(); k += 2) o.radius[std::lround(all[k])] = all[k + 1];
  return o;
}

}  // namespace

TEST_CASE("heating with the mineral mismatch breaks the same bonds on 1, 2 and 3 ranks", "[mpi][heat][minerals]") {
  const Comm w = Comm::world();
  const auto out = rockdem_test::on_each_rank_count([&](const Comm& c) { return heat_lattice(c); });
  if (!w.root()) return;
  const Outcome& one = out.at(1);
  REQUIRE(one.radius.size() == static_cast<std::size_t>(kNSide * kNSide * kNSide));
  INFO("1 rank: " << one.broken << " bonds broken, " << one.cement << " lost their cement, " << one.bonds
                  << " intact, mean |Fn| " << one.mean_force << " N");
  CHECK(one.broken > 100);  // the mismatch and the transition break bonds by themselves
  CHECK(one.cement > 0);
  for (const auto& [k, o] : out) {
    if (k == 1) continue;
    double dr = 0.0;
    for (const auto& [g, r] : one.radius) dr = std::max(dr, std::abs(r - o.radius.at(g)));
    INFO(k << " ranks: " << o.broken << " broken, " << o.cement << " cement, mean |Fn| " << o.mean_force
           << " N (relative difference " << std::abs(o.mean_force / one.mean_force - 1.0) << "), max radius difference "
           << dr << " m");
    CHECK(o.broken == one.broken);
    CHECK(o.cement == one.cement);
    CHECK(o.bonds == one.bonds);
    CHECK(o.mean_force == Approx(one.mean_force).epsilon(1e-9));  // sums in another order
    CHECK(dr < 1e-18);  // radii from the same draws and temperatures: the same bits (~1e-19 m)
  }
}

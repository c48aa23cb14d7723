// The heated zone (scenarios/cutting/heated_zone.*) under MPI: a free bonded lattice (no walls)
// under a zone so long-heated that f ~ 1 everywhere expands as a whole by alpha dT, breaks no
// bond (a free body heated uniformly carries no thermal stress), and does the same on 1, 2 and
// 3 ranks.
#include <catch2/catch.hpp>

#include "jittered_lattice.hpp"
#include "sub_comm.hpp"

#include <cmath>
#include <map>
#include <vector>

#include "parallel/engine.hpp"
#include "scenarios/cutting/heated_zone.hpp"

using namespace rockdem;

namespace {

constexpr int kNSide = 6;
constexpr double kSpacing = 1.3e-3;
constexpr double kT0 = 298.15, kTip = 798.15;  // dT = 500 K
constexpr double kAlpha = 5.6e-6;              // the study's (Table 5): alpha dT = 2.8e-3

EngineSettings zone_settings() {
  EngineSettings s;
  // Soft springs against the lattice's initial overlaps; the bonds hold the lattice together.
  // Local damping makes each relaxation quasi-static.
  s.contact.use_emod = false;
  s.contact.kn = 100.0;
  s.contact.ks = 100.0;
  s.contact.fric = 0.5;
  s.motion.local_damping = 0.7;
  s.skin = 1e-4;
  s.rebalance_every = 5;
  const double L = kNSide * kSpacing;
  s.domain = Box{Vec3::Constant(-1e-3), Vec3::Constant(L + 1e-3)};
  s.thermal.expansion = s.thermal.bond_expansion = kAlpha;
  return s;
}

// sum |x - c|^2 / N over all balls, c their centroid (collective).
double gyration_squared(const Engine& e) {
  const ParticleStore& p = e.particles();
  std::vector<double> s = {0, 0, 0, 0};
  for (std::size_t i = 0; i < p.n_owned; ++i) s[0] += p.x[i].x(), s[1] += p.x[i].y(), s[2] += p.x[i].z(), s[3] += 1;
  e.comm().sum_in_place(s);
  const Vec3 c = Vec3(s[0], s[1], s[2]) / s[3];
  double r2 = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) r2 += (p.x[i] - c).squaredNorm();
  return e.comm().sum(r2) / s[3];
}

double radius_sum(const Engine& e) {
  double r = 0.0;
  for (std::size_t i = 0; i < e.particles().n_owned; ++i) r += e.particles().r[i];
  return e.comm().sum(r);
}

struct Outcome {
  HeatedZoneOutcome zone;
  double strain = 0.0;         // of the lattice: R_g after / R_g before - 1
  double radius_strain = 0.0;  // of the balls: sum R after / sum R before - 1
  long bonds = 0;
};

Outcome heat_lattice(const Comm& c) {
  Engine e(c, zone_settings());
  rockdem_test::for_each_lattice_site(c, kNSide, kSpacing, [&](long g, Vec3 x, double r, int) {
    const std::size_t q = e.particles().add_owned(g, x, r, 2650.0);
    e.particles().temp[q] = e.particles().temp_ref[q] = kT0;
  });
  e.initialize();
  BondParams bp;
  bp.seed = 11;
  bp.theta = 1.0;       // every pair within the gap, so that the lattice is one body
  bp.gap_ratio = 0.12;  // the axis neighbours (centre distances up to ~1.1 a)
  Outcome o;
  o.bonds = e.install_bonds(bp);
  e.run(200);  // the contacts' initial overlaps against the bonds
  const double rg0 = gyration_squared(e), r0 = radius_sum(e);
  HeatedZoneSettings z;
  z.rock_temperature = kT0;
  z.tip_temperature = kTip;
  z.tip_width = 1.0;  // one strip over the whole lattice
  z.time = 1e24;      // L = 2 sqrt(kappa t_h) ~ 1e9 m: f = 1 - 1e-11 at the lattice's depths
  z.increments = 10;
  z.relax_steps = 300;
  z.relax_ratio = 0.0;  // no early end: the same steps on every rank count
  const std::vector<double> track = {0.5 * kNSide * kSpacing};
  o.zone = apply_heated_zone(e, track, kNSide * kSpacing, z);
  o.strain = std::sqrt(gyration_squared(e) / rg0) - 1.0;
  o.radius_strain = radius_sum(e) / r0 - 1.0;
  return o;
}

}  // namespace

TEST_CASE("a free lattice in a uniform heated zone expands by alpha dT on 1, 2 and 3 ranks", "[mpi][heat][cutting]") {
  const Comm w = Comm::world();
  const auto out = rockdem_test::on_each_rank_count([&](const Comm& c) { return heat_lattice(c); });
  if (!w.root()) return;
  const Outcome& one = out.at(1);
  const double expected = kAlpha * (kTip - kT0);
  INFO("1 rank: " << one.bonds << " bonds, lattice strain " << one.strain << ", ball strain " << one.radius_strain
                  << " (alpha dT = " << expected << "), " << one.zone.heated << " heated, T mean " << one.zone.t_mean
                  << " K, " << one.zone.mech_steps << " mechanical steps, broken " << one.zone.broken_tension << " + "
                  << one.zone.broken_shear);
  REQUIRE(one.bonds > 300);  // ~2.6 per ball: one connected body
  const long balls = kNSide * kNSide * kNSide;
  CHECK(one.zone.heated == balls);
  CHECK(one.zone.t_mean == Approx(kTip).epsilon(1e-9));
  CHECK(one.zone.t_max <= kTip);
  CHECK(one.zone.increments == 10);
  CHECK(one.zone.mech_steps == 10 * 300);
  CHECK(one.zone.broken_tension + one.zone.broken_shear == 0);
  // The balls grow by alpha R dT in ten compounding increments: (1 + alpha dT / 10)^10 - 1,
  // alpha dT (1 + 0.45 alpha dT + ...).
  const double compounded = std::pow(1.0 + expected / 10, 10) - 1.0;
  CHECK(one.radius_strain == Approx(compounded).epsilon(1e-9));
  // The lattice follows its bonds' and balls' expansion, up to what the relaxations leave
  // (measured: 4e-5 relative from the compounded growth, 1.2e-3 = 0.45 alpha dT from alpha dT).
  CHECK(one.strain == Approx(compounded).epsilon(1e-3));
  CHECK(one.strain == Approx(expected).epsilon(expected));  // alpha dT to first order
  for (const auto& [k, o] : out) {
    if (k == 1) continue;
    INFO(k << " ranks: lattice strain " << o.strain << " (1 rank: " << one.strain << "), broken "
           << o.zone.broken_tension + o.zone.broken_shear);
    CHECK(o.bonds == one.bonds);
    CHECK(o.zone.heated == one.zone.heated);
    CHECK(o.zone.mech_steps == one.zone.mech_steps);
    CHECK(o.zone.broken_tension == one.zone.broken_tension);
    CHECK(o.zone.broken_shear == one.zone.broken_shear);
    CHECK(o.zone.t_mean == Approx(one.zone.t_mean).epsilon(1e-12));
    CHECK(o.radius_strain == Approx(one.radius_strain).epsilon(1e-9));
    // Local damping's sign(v) turns the force sums' round-off into small differences
    // (measured: 2e-6 relative on 2 and 3 ranks).
    CHECK(o.strain == Approx(one.strain).epsilon(1e-4));
  }
}

// Thermal expansion of balls and parallel bonds (physics.md §9, §15.7 test 6): a free,
// uniformly heated bonded block strains by alpha dT without stress or breaks; a fully
// constrained bond builds E_b alpha dT; the bond takes the mean of its ends' increments;
// radius growth beyond the skin is caught by a rebuild.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

#include "parallel/engine.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;

namespace {

constexpr double kRho = 2650.0;
constexpr double kAlpha = 5.6e-6;  // Pan et al. (2024) Table 5 [1/K]
constexpr double kEb = 1.2e9;      // E_p of Table 2 [Pa]

EngineSettings expansion_settings() {
  EngineSettings s;
  s.contact.use_emod = true;
  s.contact.emod = 1.2e9;
  s.contact.kratio = 1.0;
  s.contact.fric = 0.97;
  s.motion.local_damping = 0.7;
  s.skin = 1.0e-4;
  s.domain.lo = Vec3::Constant(-0.02);
  s.domain.hi = Vec3::Constant(0.02);
  s.thermal.expansion = kAlpha;
  s.thermal.bond_expansion = kAlpha;
  return s;
}

// Every touching pair bonded, lambda = 1, Table 2 mean strengths without scatter.
BondParams all_bonded() {
  BondParams b;
  b.emod = kEb;
  b.kratio = 1.0;
  b.rsd = 0.0;
  b.mode = ThetaMode::kRadiusMultiplier;
  b.theta = 1.0;
  b.gap = 1e-9;
  return b;
}

void set_all_temperatures(Engine& e, double t) {
  auto& p = e.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) p.temp[i] = t;
}

}  // namespace

TEST_CASE("free uniform heating of an unconfined bonded block: strain alpha dT, no stress, no breaks",
          "[heat][expansion]") {
  auto e = std::make_unique<Engine>(Comm::world(), expansion_settings());
  // A 4 x 4 x 4 simple cubic block of touching balls, two radii on alternating planes so
  // bonds join unequal balls too.
  const int n = 4;
  const double ra = 0.5e-3, rb = 0.6e-3;
  std::vector<double> zs(n);
  for (int k = 1; k < n; ++k) zs[k] = zs[k - 1] + (k % 2 ? ra + rb : rb + ra);
  GlobalId g = 0;
  const double a = 2 * rb;  // in-plane spacing: balls of a plane touch only when r = rb
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double r = (k % 2) ? rb : ra;
        const std::size_t q = e->particles().add_owned(g++, Vec3(i * a, j * a, zs[k]), r, kRho);
        e->particles().temp[q] = 298.15;
      }
  e->initialize();
  const long bonds = e->install_bonds(all_bonded());
  REQUIRE(bonds == 96);  // 2 x 24 in the rb planes, 3 x 16 between planes
  // Reference: centre distance of every bonded pair, by gid.
  auto pair_lengths = [&] {
    std::map<std::pair<GlobalId, GlobalId>, double> len;
    const auto& p = e->particles();
    const auto& pl = e->pairs();
    for (std::size_t i = 0; i < p.n_owned; ++i)
      for (std::uint32_t k = pl.offset[i]; k < pl.offset[i + 1]; ++k)
        if (pl.bond[k] >= 0) len[{p.gid[i], p.gid[pl.j[k]]}] = (p.x[pl.j[k]] - p.x[i]).norm();
    return len;
  };
  const auto len0 = pair_lengths();
  // Heat to 900 C in 25 K increments, each applied then relaxed (the quasi-static schedule).
  const double t_end = 900.0 + 273.15;
  for (double t = 298.15 + 25.0; t <= t_end + 1e-9; t += 25.0) {
    set_all_temperatures(*e, std::min(t, t_end));
    e->apply_thermal_strains();
    e->run(400);
  }
  e->run(3000);
  const double dT = t_end - 298.15;
  // dR = alpha R dT on the current radius compounds over the 35 increments of 25 K (the
  // bond length likewise): (1 + 25 alpha)^35 - 1 = alpha dT (1 + 2.4e-3).
  const double strain = std::pow(1.0 + 25.0 * kAlpha, 35) - 1.0;
  const auto len1 = pair_lengths();
  REQUIRE(len1.size() == len0.size());
  double worst = 0;
  for (const auto& [key, l0] : len0) worst = std::max(worst, std::abs((len1.at(key) / l0 - 1.0) / strain - 1.0));
  CHECK(worst < 1e-4);  // the free thermal strain on every bond, to 0.01 % (measured 1.6e-6)
  // Stress-free: bond normal forces tiny against the constrained value kn_b A alpha L dT.
  const auto& pl = e->pairs();
  double fmax = 0, fref = 0;
  for (std::size_t b = 0; b < pl.bonds.size(); ++b) {
    fmax = std::max(fmax, std::abs(pl.bonds[b].fn));
    fref = std::max(fref, pl.bonds[b].kn * pl.bonds[b].area() * kAlpha * 2 * ra * dT);
  }
  CHECK(fmax < 1e-4 * fref);  // measured 2e-6
  const GlobalStats gs = e->stats();
  CHECK(gs.broken_tension + gs.broken_shear == 0);
  CHECK(gs.bonds == bonds);
  // Radii grew by the same strain, exactly.
  const auto& p = e->particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    const double r0 = ((p.gid[i] / (n * n)) % 2) ? rb : ra;
    CHECK(p.r[i] / r0 - 1.0 == Approx(strain).epsilon(1e-12));
    CHECK(p.temp_ref[i] == p.temp[i]);
    CHECK(p.m[i] == Approx(rockdem::test::sphere_mass(r0, kRho)).epsilon(1e-15));  // mass kept
  }
}

TEST_CASE("a fully constrained bond builds sigma = E_b alpha dT; the bond takes the mean increment",
          "[heat][expansion]") {
  const double r1 = 0.6e-3, r2 = 0.5e-3;
  for (int heated : {2, 1}) {  // both ends, or only body 1
    auto e = std::make_unique<Engine>(Comm::world(), expansion_settings());
    auto& p = e->particles();
    p.add_owned(0, Vec3::Zero(), r1, kRho);
    p.add_owned(1, Vec3(r1 + r2, 0, 0), r2, kRho);
    for (std::size_t i = 0; i < 2; ++i) {
      p.flags[i] = kFixedVelocity;
      p.temp[i] = 298.15;
    }
    e->initialize();
    REQUIRE(e->install_bonds(all_bonded()) == 1);
    const double dT = 500.0;
    for (std::size_t i = 0; i < 2; ++i)
      if (heated == 2 || e->particles().gid[i] == 0) e->particles().temp[i] += dT;
    e->apply_thermal_strains();
    const BondState& b = e->pairs().bonds.at(0);
    const double dtbar = heated == 2 ? dT : 0.5 * dT;
    // kn_b = E_b / (R1 + R2), L = R1 + R2: sigma = kn_b alpha L dT = E_b alpha dT (§9.3).
    CHECK(b.fn / b.area() == Approx(kEb * kAlpha * dtbar).epsilon(1e-12));
    e->step();
    // The linear part sees the radius growth as overlap: kn alpha (R1 dT1 + R2 dT2).
    const auto& q = e->particles();
    const double grow = kAlpha * (r1 * dT + (heated == 2 ? r2 * dT : 0.0));
    const double kn = e->settings().contact.normal_stiffness(r1, r2);
    CHECK(e->pairs().state.at(0).fn == Approx(kn * grow).epsilon(1e-9));
    const std::size_t a = index_of(q, 0);
    CHECK(q.r[a] == Approx(r1 * (1 + kAlpha * dT)).epsilon(1e-15));
    // Compression: the constrained bond pushes body 2 (+x) away, i.e. force on body 2 along +x.
    CHECK(q.f[index_of(q, 1)].x() > 0.0);
  }
}

TEST_CASE("strains applied in fractions add up to the whole increment", "[heat][expansion]") {
  auto e = std::make_unique<Engine>(Comm::world(), expansion_settings());
  auto& p = e->particles();
  p.add_owned(0, Vec3::Zero(), 0.5e-3, kRho);
  p.flags[0] = kFixedVelocity;
  p.temp[0] = 300.0;
  e->initialize();
  e->particles().temp[0] = 700.0;
  for (int k = 0; k < 4; ++k) e->apply_thermal_strains(1.0 / (4 - k));
  CHECK(e->particles().temp_ref[0] == 700.0);
  CHECK(e->particles().r[0] == Approx(0.5e-3 * std::pow(1 + kAlpha * 100.0, 4)).epsilon(1e-14));
  CHECK(e->thermal_stats().pending == 0.0);
}

// The heating scenario's strain trigger counts the particles that have moved a set amount,
// so that one rattler joining the pipe network does not force a strain step by itself.
TEST_CASE("count_pending counts the particles whose pending change reached the threshold", "[heat][expansion]") {
  auto e = std::make_unique<Engine>(Comm::world(), expansion_settings());
  auto& p = e->particles();
  const double dT[4] = {0.0, 9.999, 10.0, -25.0};  // K since the reference
  for (int k = 0; k < 4; ++k) {
    p.add_owned(k, Vec3(0.004 * k, 0.0, 0.0), 0.5e-3, kRho);  // apart: no contacts
    p.flags[k] = kFixedVelocity;
    p.temp[k] = 300.0;
  }
  e->initialize();
  for (int k = 0; k < 4; ++k) e->particles().temp[index_of(e->particles(), k)] += dT[k];
  CHECK(e->count_pending(10.0) == 2);  // |dT| >= 10: the last two, cooling counts too
  CHECK(e->count_pending(5.0) == 3);
  CHECK(e->thermal_stats().pending == Approx(25.0).epsilon(1e-12));
  e->apply_thermal_strains();
  CHECK(e->count_pending(1e-9) == 0);  // applied: nothing pending
}

TEST_CASE("radius growth past half the skin triggers a neighbour rebuild, so new contacts are found",
          "[heat][expansion]") {
  EngineSettings s = expansion_settings();
  s.skin = 1.0e-5;
  s.thermal.expansion = 1.0e-3;  // exaggerated so a few kelvin close a 20 um gap
  auto e = std::make_unique<Engine>(Comm::world(), s);
  auto& p = e->particles();
  const double r = 0.5e-3, gap = 2.0e-5;  // beyond the skin: not listed at the first build
  p.add_owned(0, Vec3::Zero(), r, kRho);
  p.add_owned(1, Vec3(2 * r + gap, 0, 0), r, kRho);
  for (std::size_t i = 0; i < 2; ++i) {
    p.flags[i] = kFixedVelocity;
    p.temp[i] = 300.0;
  }
  e->initialize();
  e->step();
  REQUIRE(e->pairs().size() == 0);
  const long builds = e->counters().rebuilds;
  for (std::size_t i = 0; i < 2; ++i) e->particles().temp[i] = 330.0;  // dR = 1e-3 * 0.5e-3 * 30 = 15 um
  e->apply_thermal_strains();
  e->step();
  CHECK(e->counters().rebuilds == builds + 1);
  REQUIRE(e->pairs().size() == 1);
  CHECK(e->pairs().state.at(0).fn > 0.0);  // overlap 2 * 15 - 20 = 10 um
  CHECK(e->pairs().state.at(0).fn == Approx(e->pairs().kn.at(0) * 1.0e-5).epsilon(1e-6));
}

// Temperature-dependent laws (core/thermal_law.hpp): the registry, the "none" default, the
// linear strength-degradation example against its formula, and its effect on a bond: a
// hot bond pulled in tension breaks at f(T) sigma_c.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <numbers>

#include "io/config.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/thermal_config.hpp"
#include "test_helpers.hpp"

using namespace rockdem;
using rockdem::test::index_of;

TEST_CASE("thermal law registry: none is the identity, unknown names and parameters are refused", "[heat][law]") {
  const auto& reg = thermal_law_registry();
  REQUIRE(reg.count("none") == 1);
  REQUIRE(reg.count("linear_strength") == 1);
  const ThermalLaw none = make_thermal_law("none");
  CHECK_FALSE(none.active());  // the kernels skip it
  const ThermalFactors f = none(1500.0);
  CHECK(f.bond_stiffness == 1.0);
  CHECK(f.bond_strength == 1.0);
  CHECK(f.friction == 1.0);
  CHECK_THROWS_WITH(make_thermal_law("linear_strenght"), Catch::Contains("known: linear_strength, none"));
  CHECK_THROWS_WITH(make_thermal_law("linear_strength", {{"slope", 1.0}}),
                    Catch::Contains("no parameter 'slope'") && Catch::Contains("threshold, rate, floor"));
  // Factors outside their ranges (here a negative strength factor) are refused.
  CHECK_THROWS_WITH(make_thermal_law("linear_strength", {{"floor", -0.5}, {"rate", 1.0}}),
                    Catch::Contains("outside their ranges"));
}

TEST_CASE("linear_strength: f = 1 up to T0, then max(floor, 1 - rate (T - T0))", "[heat][law]") {
  const ThermalLaw law = make_thermal_law("linear_strength", {{"threshold", 573.15}, {"rate", 1e-3}, {"floor", 0.2}});
  REQUIRE(law.active());
  CHECK(law(298.15).bond_strength == 1.0);
  CHECK(law(573.15).bond_strength == 1.0);
  CHECK(law(873.15).bond_strength == Approx(0.7).epsilon(1e-14));
  CHECK(law(2000.0).bond_strength == 0.2);
  CHECK(law(873.15).bond_stiffness == 1.0);
  CHECK(law(873.15).friction == 1.0);
}

TEST_CASE("thermal_law is read from the configuration with clear errors", "[heat][law][config]") {
  Config cfg = Config::from_string("[thermal_law]\nname = \"linear_strength\"\nrate = 5e-4\n", "<test>");
  const ThermalLaw law = read_thermal_law(cfg);
  CHECK(law.name == "linear_strength");
  CHECK(law.params.at(1) == 5e-4);
  CHECK(law.params.at(0) == 573.15);
  cfg.check_unknown();
  Config bad = Config::from_string("[thermal_law]\nname = \"melting\"\n", "<test>");
  CHECK_THROWS_AS(read_thermal_law(bad), ConfigError);
  Config typo = Config::from_string("[thermal_law]\nname = \"linear_strength\"\nthreshhold = 600.0\n", "<test>");
  read_thermal_law(typo);
  CHECK_THROWS_WITH(typo.check_unknown(), Catch::Contains("thermal_law.threshhold"));
}

namespace {

// Two bonded balls pulled apart along x at constant speed; the temperature of both balls
// is `temp`. Returns the bond's tensile stress -Fn/A at the break and the stress increment
// of one step.
std::pair<double, double> tension_break_stress(const ThermalLaw& law, double temp) {
  constexpr double r = 1.0e-3, Eb = 1.0e9, dt = 1e-7, v = 0.02, ten = 1.0e6;
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 2.0e6;
  s.contact.ks = 1.0e6;
  s.dt = dt;
  s.domain.lo = Vec3::Constant(-0.01);
  s.domain.hi = Vec3::Constant(0.01);
  s.thermal_law = law;
  auto e = std::make_unique<Engine>(Comm::world(), s);
  auto& p = e->particles();
  for (GlobalId g : {0, 1}) {
    const std::size_t i = p.add_owned(g, Vec3(g == 0 ? -r : r, 0, 0), r, 2650.0);
    p.flags[i] = kFixedVelocity;
    p.temp[i] = temp;
  }
  e->initialize();
  BondParams bp;
  bp.emod = Eb;
  bp.ten = ten;
  bp.coh = 1.0e8;  // shear never governs
  bp.rsd = 0.0;
  bp.mode = ThetaMode::kRadiusMultiplier;
  bp.theta = 1.0;
  bp.gap = 1e-12;
  REQUIRE(e->install_bonds(bp) == 1);
  e->particles().v[index_of(e->particles(), 1)] = Vec3(v, 0, 0);
  const double area = std::numbers::pi * r * r;
  for (int k = 0; k < 100000; ++k) {
    e->step();
    const auto br = e->take_breaks();
    if (!br.empty()) return {-br[0].fn / area, Eb / (2 * r) * v * dt};
  }
  FAIL("the bond did not break");
  return {};
}

}  // namespace

TEST_CASE("a hot bond breaks at the degraded strength f(T) sigma_c, a cold one at sigma_c", "[heat][law][bond]") {
  const ThermalLaw law = make_thermal_law("linear_strength", {{"threshold", 573.15}, {"rate", 2e-4}});
  const double hot = 900.0 + 273.15;
  const double f = 1.0 - 2e-4 * (hot - 573.15);  // 0.88
  const auto [cold_sigma, inc] = tension_break_stress(law, 298.15);
  const auto [hot_sigma, inc2] = tension_break_stress(law, hot);
  CHECK(cold_sigma >= 1.0e6 * (1 - 1e-9));
  CHECK(cold_sigma < 1.0e6 + inc * (1 + 1e-6));
  CHECK(hot_sigma >= f * 1.0e6 * (1 - 1e-9));
  CHECK(hot_sigma < f * 1.0e6 + inc2 * (1 + 1e-6));
  // The identity law reproduces the lawless engine bit for bit.
  const auto [none_sigma, inc3] = tension_break_stress(make_thermal_law("none"), hot);
  CHECK(none_sigma == cold_sigma);
}

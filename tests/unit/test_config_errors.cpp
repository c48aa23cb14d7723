// Bad input gets a clear error naming the file, the key and what was expected.
#include <catch2/catch.hpp>

#include "io/config.hpp"
#include "scenarios/blocks/engine_config.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

TEST_CASE("a missing required key names the key and the expected type", "[config]") {
  Config c = Config::from_string("[pack]\nstress = 1e5\n", "case.toml");
  CHECK_THROWS_WITH(c.require_double("pack.porosity"),
                    Contains("case.toml") && Contains("missing required key 'pack.porosity'") && Contains("a number"));
}

TEST_CASE("a wrong type names the key, the expected and the found type", "[config]") {
  Config c = Config::from_string("[particles]\ndensity = \"heavy\"\n", "case.toml");
  CHECK_THROWS_WITH(c.get_double("particles.density", 2650.0),
                    Contains("case.toml: key 'particles.density': expected a number, got a string"));
  Config b = Config::from_string("[pack]\ngrowth_stages = 2.5\n", "case.toml");
  CHECK_THROWS_WITH(b.get_int("pack.growth_stages", 20), Contains("expected an integer, got a number"));
}

TEST_CASE("an unknown key is reported with a suggestion", "[config]") {
  Config c = Config::from_string("[pack]\nporosty = 0.4\n", "case.toml");
  c.get_double("pack.porosity", 0.37);
  CHECK_THROWS_WITH(c.check_unknown(),
                    Contains("case.toml: unknown key 'pack.porosty'") && Contains("did you mean 'pack.porosity'?"));
}

TEST_CASE("a negative radius is rejected with its value and the bound", "[config]") {
  Config c = Config::from_string("[particles]\nradius_min = -0.5e-3\n", "case.toml");
  CHECK_THROWS_WITH(read_particle_spec(c), Contains("case.toml: key 'particles.radius_min' = -0.0005: must be > 0"));
  Config d = Config::from_string("[particles]\nradius_min = 1e-3\nradius_max = 0.5e-3\n", "case.toml");
  CHECK_THROWS_WITH(read_particle_spec(d),
                    Contains("'particles.radius_max'") && Contains("must be >= particles.radius_min"));
}

TEST_CASE("a choice outside its set lists the allowed values", "[config]") {
  Config c = Config::from_string("[contact]\nstiffness = \"hertz\"\n", "case.toml");
  CHECK_THROWS_WITH(read_engine_settings(c), Contains("'hertz' is not one of: emod, fixed"));
}

TEST_CASE("TOML syntax errors carry file, line and column", "[config]") {
  CHECK_THROWS_WITH(Config::from_string("[pack]\nporosity = = 0.4\n", "case.toml"), Contains("case.toml:2:"));
}

TEST_CASE("--set overrides are typed and recorded in the resolved configuration", "[config]") {
  Config c = Config::from_string("[pack]\nporosity = 0.37\n", "case.toml");
  c.set("pack.porosity=0.4");
  c.set("run.output=out/x");  // a bare word becomes a string
  CHECK(c.get_double("pack.porosity", 0.0) == Approx(0.4));
  CHECK(c.get_string("run.output", "") == "out/x");
  CHECK(c.get_double("pack.stress", 1e5) == 1e5);  // default recorded too
  const std::string r = c.resolved_toml();
  CHECK_THAT(r, Contains("porosity = 0.4") && Contains("stress = 100000"));
  CHECK_THROWS_AS(c.set("no_equals_sign"), ConfigError);
}

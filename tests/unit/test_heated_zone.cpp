// The prescribed heated zone of the cutting scenario (scenarios/cutting/heated_zone.*): the field
// against erfc values written out (the 1-D solution for a surface held at a fixed temperature),
// its symmetry about each track, T0 far from the tracks, and the keys.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <vector>

#include "io/config.hpp"
#include "scenarios/cutting/cut_heating.hpp"
#include "scenarios/cutting/heated_zone.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

namespace {

HeatedZoneSettings zone() {
  HeatedZoneSettings s;
  s.rock_temperature = 298.15;
  s.tip_temperature = 873.15;
  s.tip_width = 0.020;
  s.time = 100.0;  // L = 2 sqrt(2.4e-7 100) = 9.798 mm
  return s;
}

}  // namespace

TEST_CASE("heated zone: the depth profile under the strip is erfc(d / 2 sqrt(kappa t_h))", "[cutting][heat]") {
  const HeatedZoneSettings s = zone();
  const double L = s.diffusion_length();
  CHECK(L == Approx(2.0 * std::sqrt(2.4e-5)).epsilon(1e-14));
  // erfc at 0, 0.25, 0.5, 1, 2, written out (mpmath at 20 digits, rounded).
  const std::array<std::pair<double, double>, 5> table = {{{0.0, 1.0},
                                                           {0.25, 0.723673609831763},
                                                           {0.5, 0.479500122186953},
                                                           {1.0, 0.157299207050285},
                                                           {2.0, 0.00467773498104727}}};
  const std::vector<double> track = {0.01};
  const double surface = 0.05;
  for (const auto& [u, erfc_u] : table) {
    INFO("depth " << u << " L");
    CHECK(heated_zone_profile(u * L, 0.0, 0.5 * s.tip_width, L) == Approx(erfc_u).epsilon(1e-12));
    // Anywhere across the strip's width the same 1-D profile.
    CHECK(heated_zone_profile(u * L, 0.4 * s.tip_width, 0.5 * s.tip_width, L) == Approx(erfc_u).epsilon(1e-12));
    const Vec3 x(0.123, 0.01, surface - u * L);
    CHECK(heated_zone_temperature(x, track, surface, s) ==
          Approx(s.rock_temperature + (s.tip_temperature - s.rock_temperature) * erfc_u).epsilon(1e-12));
  }
  // Beyond the strip's edge the same decay sideways, and the two multiply.
  CHECK(heated_zone_profile(0.0, 0.5 * s.tip_width + L, 0.5 * s.tip_width, L) ==
        Approx(0.157299207050285).epsilon(1e-12));
  CHECK(heated_zone_profile(0.5 * L, -(0.5 * s.tip_width + L), 0.5 * s.tip_width, L) ==
        Approx(0.479500122186953 * 0.157299207050285).epsilon(1e-12));
  // Above the surface (a ball's centre never is): the surface value.
  CHECK(heated_zone_profile(-0.001, 0.0, 0.5 * s.tip_width, L) == 1.0);
}

TEST_CASE("heated zone: symmetric about each track, T0 far from the tracks", "[cutting][heat]") {
  const HeatedZoneSettings s = zone();
  const double L = s.diffusion_length();
  const std::vector<double> tracks = {-0.035, 0.035};
  const double surface = 0.045;
  for (double y : tracks)
    for (double e : {0.0, 0.004, 0.011, 0.017, 0.03})
      for (double d : {0.0, 0.002, 0.008, 0.02}) {
        const double left = heated_zone_temperature(Vec3(0.05, y - e, surface - d), tracks, surface, s);
        const double right = heated_zone_temperature(Vec3(0.07, y + e, surface - d), tracks, surface, s);
        INFO("track " << y << ", lateral " << e << ", depth " << d);
        CHECK(left == Approx(right).epsilon(1e-12));
        CHECK(left >= s.rock_temperature);
        CHECK(left <= s.tip_temperature);
      }
  // The hottest track's field: between the two tracks (70 mm apart, L ~ 10 mm) each point
  // takes its nearer track's value.
  const double near = heated_zone_temperature(Vec3(0, 0.005, surface), tracks, surface, s);
  const double one = heated_zone_temperature(Vec3(0, 0.005, surface), std::vector<double>{0.035}, surface, s);
  CHECK(near == one);
  // Far below (20 L: erfc(20) ~ 5e-176) and far to the side: T0.
  CHECK(heated_zone_temperature(Vec3(0, -0.035, surface - 20 * L), tracks, surface, s) == s.rock_temperature);
  CHECK(heated_zone_temperature(Vec3(0, 0.035 + 0.01 + 20 * L, surface), tracks, surface, s) == s.rock_temperature);
  // With no heating time the heat stays on the strip's surface.
  HeatedZoneSettings cold = s;
  cold.time = 0.0;
  CHECK(heated_zone_profile(0.0, 0.0, 0.01, cold.diffusion_length()) == 1.0);
  CHECK(heated_zone_profile(1e-6, 0.0, 0.01, cold.diffusion_length()) == 0.0);
}

TEST_CASE("heated zone: the keys", "[cutting][heat][config]") {
  {
    Config cfg = Config::from_string("[cut]\ncutters = 2\n", "<test>");
    CHECK(read_cut_heating(cfg) == CutHeating::kConduction);
  }
  Config cfg = Config::from_string(
      "[cut]\nheating = \"zone\"\nzone_time = 30.0\nzone_diffusivity = 1.5e-6\nzone_increments = 5\n"
      "zone_relax_steps = 300\n",
      "case.toml");
  REQUIRE(read_cut_heating(cfg) == CutHeating::kZone);
  const HeatedZoneSettings z = read_heated_zone_settings(cfg, 298.15, 873.15, 0.02);
  cfg.check_unknown();
  CHECK(z.time == 30.0);
  CHECK(z.diffusivity == 1.5e-6);
  CHECK(z.increments == 5);
  CHECK(z.relax_steps == 300);
  CHECK(z.tip_temperature == 873.15);
  CHECK(z.rock_temperature == 298.15);
  CHECK(z.tip_width == 0.02);
  CHECK(z.diffusion_length() == Approx(2.0 * std::sqrt(4.5e-5)));
  // The defaults, the required heating time and the tip temperature it needs.
  Config d = Config::from_string("[cut]\nheating = \"zone\"\nzone_time = 1.0\n", "case.toml");
  const HeatedZoneSettings dz = read_heated_zone_settings(d, 298.15, 873.15, 0.02);
  CHECK(dz.diffusivity == 2.4e-7);
  CHECK(dz.increments == 20);
  Config none = Config::from_string("[cut]\nheating = \"zone\"\n", "case.toml");
  CHECK_THROWS_WITH(read_heated_zone_settings(none, 298.15, 873.15, 0.02),
                    Contains("case.toml") && Contains("cut.zone_time"));
  CHECK_THROWS_WITH(read_heated_zone_settings(d, 298.15, std::nullopt, 0.02),
                    Contains("case.toml") && Contains("cutter.temperature_C"));
  Config bad = Config::from_string("[cut]\nheating = \"dwell_and_zone\"\n", "case.toml");
  CHECK_THROWS_WITH(read_cut_heating(bad), Contains("conduction") && Contains("zone"));
}

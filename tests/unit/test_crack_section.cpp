// The crack section across the tracks (scenarios/cutting/crack_section.hpp) on break sets with
// known depths, and the cracks.csv round trip it reads.
#include <catch2/catch.hpp>

#include <filesystem>

#include "io/csv.hpp"
#include "scenarios/blocks/loading_test.hpp"
#include "scenarios/cutting/crack_section.hpp"

using namespace rockdem;

namespace {
CrackSectionSettings two_tracks() {
  CrackSectionSettings s;
  s.x_from = 0.10;
  s.x_to = 0.13;
  s.surface = 0.075;
  s.track_y = {-0.035, 0.035};
  s.spacing = 0.070;
  s.tip_width = 0.020;
  s.y_from = -0.070;
  s.y_to = 0.070;
  s.strip = 0.010;
  return s;
}
}  // namespace

TEST_CASE("crack section: depths per cutter, the ridge between the tips, the strips", "[cutting]") {
  const CrackSectionSettings s = two_tracks();
  std::vector<CrackPoint> b;
  // Under cutter 0 at depths 1..10 mm (tension), one at 30 mm (shear).
  for (int k = 1; k <= 10; ++k) b.push_back({Vec3(0.11, -0.035, s.surface - 1e-3 * k), 1});
  b.push_back({Vec3(0.12, -0.030, s.surface - 0.030), 2});
  // The ridge (|y| < 25 mm) at 4 mm; cutter 1 at 2 mm; one outside the band in x.
  b.push_back({Vec3(0.12, 0.0, s.surface - 0.004), 2});
  b.push_back({Vec3(0.12, 0.035, s.surface - 0.002), 1});
  b.push_back({Vec3(0.05, 0.035, s.surface - 0.050), 1});
  const CrackSection c = crack_section(b, s);
  REQUIRE(c.cutters.size() == 2);
  CHECK(c.cutters[0].breaks == 12);  // y = 0 lies within S/2 of both tracks
  CHECK(c.cutters[0].tension == 10);
  CHECK(c.cutters[0].shear == 2);
  CHECK(c.cutters[0].max_depth == Approx(0.030));
  // Nearest rank: the 11th of 12 sorted depths (1..10, 4, 30 mm -> 1,2,3,4,4,5,...,10,30).
  CHECK(c.cutters[0].p90_depth == Approx(0.010));
  CHECK(c.cutters[0].mean_depth == Approx((55.0 + 30.0 + 4.0) * 1e-3 / 12.0));
  CHECK(c.cutters[1].breaks == 2);
  CHECK(c.cutters[1].max_depth == Approx(0.004));
  CHECK(c.ridge.breaks == 1);
  CHECK(c.ridge.max_depth == Approx(0.004));
  REQUIRE(c.strip_y.size() == 14);
  long total = 0;
  for (long n : c.strip_breaks) total += n;
  CHECK(total == 13);              // all but the one outside the band
  CHECK(c.strip_breaks[3] == 10);  // y in [-40, -30) mm
  CHECK(c.strip_deepest[3] == Approx(0.010));
  CHECK(c.strip_deepest[4] == Approx(0.030));  // y = -30 mm starts the next strip
}

TEST_CASE("crack section: no breaks gives zero depths", "[cutting]") {
  const CrackSection c = crack_section({}, two_tracks());
  CHECK(c.cutters[0].breaks == 0);
  CHECK(c.cutters[0].max_depth == 0.0);
  CHECK(c.ridge.p90_depth == 0.0);
}

TEST_CASE("crack points: cracks.csv read back, the cut's breaks only", "[cutting][io]") {
  const auto path = std::filesystem::temp_directory_path() / "rockdem_test_cracks.csv";
  {
    CsvWriter w(path.string(), crack_columns(), true);
    w.row({0, 0.5, 1, 2, 0.1, 0.2, 0.3, 0, 0, 1, 1, 10, 0, 1e-3});   // before the cut
    w.row({0, 1.5, 3, 4, 0.4, -0.5, 0.6, 0, 0, 1, 2, 10, 0, 1e-3});  // during it
  }
  const CsvTable t = read_csv(path.string());
  CHECK(t.columns == crack_columns());
  REQUIRE(t.rows.size() == 2);
  const std::vector<CrackPoint> p = crack_points_since(t, 1.0);
  REQUIRE(p.size() == 1);
  CHECK(p[0].x.isApprox(Vec3(0.4, -0.5, 0.6)));
  CHECK(p[0].mode == 2);
  CHECK_THROWS_AS(read_csv((path.string() + ".missing")), std::runtime_error);
  std::filesystem::remove(path);
}

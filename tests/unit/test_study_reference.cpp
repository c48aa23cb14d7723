// The study's reference values are data (data/pan2024_reference.toml): the shipped file
// holds both of the paper's room-temperature rows, each under its own name, and a damaged
// file is refused with the file and the key named.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "io/config.hpp"
#include "scenarios/blocks/study_reference.hpp"

using namespace rockdem;
using Catch::Matchers::Contains;

namespace {
const std::filesystem::path kShipped = std::filesystem::path(ROCKDEM_SOURCE_DIR) / "data" / "pan2024_reference.toml";

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("the shipped reference file holds Table 1 and Tables 3-4 apart", "[reference]") {
  const StudyReference r = read_study_reference(kShipped);
  // Pan et al. (2024), Table 1: E 26.64 / 26.63 GPa, UCS 58.72 / 59.69 MPa, phi 51.14 / 52.14 deg.
  CHECK(r.table1.e_gpa.lab == 26.64);
  CHECK(r.table1.ucs_mpa.pfc3d == 59.69);
  CHECK(r.table1.friction_angle_deg.lab == 51.14);
  REQUIRE(r.tables34.size() == 4);
  // Table 3's 25 C row is another reading of the same specimen: phi 52.14 (lab), 51.13 (PFC3D).
  const StudyHotRow* cold = r.hot_row(25.0);
  REQUIRE(cold != nullptr);
  CHECK(cold->friction_angle_deg.lab == 52.14);
  CHECK(cold->friction_angle_deg.lab != r.table1.friction_angle_deg.lab);
  CHECK(r.hot_row(900.0)->ucs_mpa.lab == 46.09);
  CHECK(r.hot_row(450.0) == nullptr);
  CHECK(r.fmax_hot_n == 70.69);
  // Table 6, the L16 design: every run once, each level of each factor four times.
  REQUIRE(r.table6.size() == 16);
  CHECK(r.table6[1].mnf_kn == 303.7);  // run 2: 25 C, P 5 mm, S 70 mm, 5 MPa
  CHECK(r.table6[1].se_mj_m3 == 27.13);
  for (const double t : {25.0, 300.0, 600.0, 900.0})
    CHECK(std::count_if(r.table6.begin(), r.table6.end(), [t](const StudyCutRow& c) { return c.temperature_c == t; }) ==
          4);
  // At S 70 mm the design has P 5 mm only: the four temperatures, each at its own confinement.
  const std::vector<StudyCutRow> s70 = r.cut_rows(5.0, 70.0);
  REQUIRE(s70.size() == 4);
  CHECK(s70[2].run == 10);
  CHECK(s70[2].confinement_mpa == 10.0);
  CHECK(s70[2].mnf_kn == 376.9);
  CHECK(r.cut_rows(5.0, 60.0).empty());
}

TEST_CASE("a reference file with a missing value or a short column is refused", "[reference][config]") {
  std::ifstream in(kShipped);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string no_e = text;
  no_e.replace(no_e.find("E_GPa = {"), 9, "E_MPa = {");
  const auto a = write_temp("rockdem_ref_no_e.toml", no_e);
  CHECK_THROWS_WITH(read_study_reference(a), Contains(a.string()) && Contains("key 'table1.E_GPa.lab'"));
  std::string short_col = text;
  short_col.replace(short_col.find("UCS_lab_MPa = [58.72, "), 22, "UCS_lab_MPa = [");
  const auto b = write_temp("rockdem_ref_short.toml", short_col);
  CHECK_THROWS_WITH(read_study_reference(b),
                    Contains("key 'tables34.UCS_lab_MPa'") && Contains("expected 4 values (one per row), got 3"));
  CHECK_THROWS_AS(read_study_reference(write_temp("rockdem_ref_bad.toml", "[table1\n")), ConfigError);
}

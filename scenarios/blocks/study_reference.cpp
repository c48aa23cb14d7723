#include "scenarios/blocks/study_reference.hpp"

#include <cmath>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/config.hpp"
#include "io/resources.hpp"

namespace rockdem {

namespace {

struct Reader {
  const toml::table& root;
  std::string file;

  [[noreturn]] void fail(std::string_view key, std::string_view what) const {
    throw ConfigError(fmt::format("{}: key '{}': {}", file, key, what));
  }
  double number(std::string_view key) const {
    const auto v = root.at_path(key).value<double>();
    if (!v) fail(key, "expected a number");
    return *v;
  }
  std::vector<double> list(std::string_view key, std::size_t n) const {
    const toml::array* a = root.at_path(key).as_array();
    if (!a) fail(key, "expected an array of numbers");
    std::vector<double> out;
    for (const toml::node& e : *a) {
      const auto v = e.value<double>();
      if (!v) fail(key, "expected an array of numbers");
      out.push_back(*v);
    }
    if (n && out.size() != n) fail(key, fmt::format("expected {} values (one per row), got {}", n, out.size()));
    return out;
  }
  LabAndModel pair(const std::string& key) const { return {number(key + ".lab"), number(key + ".pfc3d")}; }
};

}  // namespace

const StudyHotRow* StudyReference::hot_row(double t_c) const {
  for (const StudyHotRow& r : tables34)
    if (std::abs(r.temperature_c - t_c) < 0.5) return &r;
  return nullptr;
}

std::vector<StudyCutRow> StudyReference::cut_rows(double penetration_mm, double spacing_mm) const {
  std::vector<StudyCutRow> out;
  for (const StudyCutRow& r : table6)
    if (std::abs(r.penetration_mm - penetration_mm) < 0.05 && std::abs(r.spacing_mm - spacing_mm) < 0.05)
      out.push_back(r);
  return out;
}

StudyReference read_study_reference(const std::filesystem::path& file) {
  toml::table root;
  try {
    root = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}: {}", file.string(), e.description()));
  }
  const Reader r{root, file.string()};
  StudyReference s;
  s.file = file;
  s.citation = root.at_path("source.citation").value_or(std::string("Pan et al. (2024)"));
  s.table1.temperature_c = r.number("table1.temperature_C");
  s.table1.e_gpa = r.pair("table1.E_GPa");
  s.table1.ucs_mpa = r.pair("table1.UCS_MPa");
  s.table1.friction_angle_deg = r.pair("table1.friction_angle_deg");
  const std::vector<double> t = r.list("tables34.temperature_C", 0);
  const auto phi_lab = r.list("tables34.friction_angle_lab_deg", t.size());
  const auto phi_sim = r.list("tables34.friction_angle_pfc3d_deg", t.size());
  const auto ucs_lab = r.list("tables34.UCS_lab_MPa", t.size());
  const auto ucs_sim = r.list("tables34.UCS_pfc3d_MPa", t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    s.tables34.push_back({t[k], {phi_lab[k], phi_sim[k]}, {ucs_lab[k], ucs_sim[k]}});
  s.fmax_cold_n = r.number("figure10.max_contact_force_cold_N");
  s.fmax_hot_n = r.number("figure10.max_contact_force_hot_N");
  const std::vector<double> run = r.list("table6.run", 0);
  const auto t6 = r.list("table6.temperature_C", run.size());
  const auto p6 = r.list("table6.penetration_mm", run.size());
  const auto s6 = r.list("table6.spacing_mm", run.size());
  const auto c6 = r.list("table6.confinement_MPa", run.size());
  const auto f6 = r.list("table6.MNF_kN", run.size());
  const auto e6 = r.list("table6.SE_MJ_per_m3", run.size());
  for (std::size_t k = 0; k < run.size(); ++k)
    s.table6.push_back({static_cast<int>(run[k]), t6[k], p6[k], s6[k], c6[k], f6[k], e6[k]});
  return s;
}

const StudyReference& study_reference() {
  static const StudyReference ref = read_study_reference(require_resource("data", "pan2024_reference.toml"));
  return ref;
}

}  // namespace rockdem

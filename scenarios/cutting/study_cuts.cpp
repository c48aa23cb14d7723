#include "scenarios/cutting/study_cuts.hpp"

#include <fmt/format.h>

#include "scenarios/blocks/study_reference.hpp"

namespace rockdem {

std::string study_cuts_markdown(double penetration, double spacing) {
  const auto rows = study_reference().cut_rows(penetration * 1e3, spacing * 1e3);
  if (rows.empty()) return {};
  std::string md = fmt::format(
      "\nThe study's runs at P {:.3g} mm and S {:.3g} mm ({}, Table 6: the 1 m disc, each at its own tip "
      "temperature and confinement):\n\n| run | tip (C) | confinement (MPa) | MNF (kN) | SE (MJ/m^3) |\n|---|---|---|---|---|\n",
      penetration * 1e3, spacing * 1e3, study_reference().citation);
  for (const StudyCutRow& r : rows)
    md += fmt::format("| {} | {:g} | {:g} | {:g} | {:g} |\n", r.run, r.temperature_c, r.confinement_mpa, r.mnf_kn,
                      r.se_mj_m3);
  return md;
}

Json study_cuts_json(double penetration, double spacing) {
  Json a = Json::array();
  for (const StudyCutRow& r : study_reference().cut_rows(penetration * 1e3, spacing * 1e3))
    a.push_back({{"run", r.run},
                 {"tip_temperature_C", r.temperature_c},
                 {"confinement_MPa", r.confinement_mpa},
                 {"MNF_kN", r.mnf_kn},
                 {"SE_MJ_m3", r.se_mj_m3}});
  return a;
}

}  // namespace rockdem

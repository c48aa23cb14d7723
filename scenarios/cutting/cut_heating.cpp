#include "scenarios/cutting/cut_heating.hpp"

namespace rockdem {

CutHeating read_cut_heating(Config& cfg) {
  const std::string h = cfg.get_choice("cut.heating", "conduction", {"conduction", "dwell", "zone"});
  return h == "zone" ? CutHeating::kZone : h == "dwell" ? CutHeating::kDwell : CutHeating::kConduction;
}

const char* cut_heating_name(CutHeating h) {
  return h == CutHeating::kZone ? "zone" : h == CutHeating::kDwell ? "dwell" : "conduction";
}

}  // namespace rockdem

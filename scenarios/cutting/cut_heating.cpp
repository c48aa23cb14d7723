#include "scenarios/cutting/cut_heating.hpp"

namespace rockdem {

CutHeating read_cut_heating(Config& cfg) {
  return cfg.get_choice("cut.heating", "conduction", {"conduction", "zone"}) == "zone" ? CutHeating::kZone
                                                                                       : CutHeating::kConduction;
}

const char* cut_heating_name(CutHeating h) { return h == CutHeating::kZone ? "zone" : "conduction"; }

}  // namespace rockdem

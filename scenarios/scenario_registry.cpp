#include "scenarios/scenario.hpp"

namespace rockdem {

const std::map<std::string, ScenarioInfo>& scenario_registry() {
  static const std::map<std::string, ScenarioInfo> registry{
      {"pack", {"pack and settle a cylindrical specimen (radius expansion + servo walls)", &run_pack, true}},
      {"compression",
       {"bonded cylinder: UCS and triaxial tests, E, nu, UCS, Mohr-Coulomb c and phi", &run_compression, true}},
      {"calibrate",
       {"search micro-parameters for macro targets (E, UCS, phi, nu) with compression tests", &run_calibrate, true}},
      {"heat",
       {"bonded specimen heated from its walls: temperature field, thermal cracking, contact forces; "
        "effective conductivity",
        &run_heat, true}},
      {"hot_compression",
       {"UCS and triaxial tests on specimens heated to each temperature (the study's Tables 3, 4)",
        &run_hot_compression, true}},
      {"cutting",
       {"linear cut by disc cutters over a bonded rock block under confinement: forces, specific energy, CSM "
        "estimate, broken bonds, chips",
        &run_cutting, true}},
      {"gap",
       {"sim-to-real gap: lab data against the model over packing seeds (`rockdem gap`; cases run as parallel "
        "cached jobs)",
        &run_gap}},
      {"granular_bench", {"W1 benchmark: time a dense packed granular workload", &run_granular_bench}},
  };
  return registry;
}

}  // namespace rockdem

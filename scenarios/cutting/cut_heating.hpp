#pragma once
// How the cutters' heat reaches the rock (cut.heating; docs/cutting.md, "Heat: the three
// readings"):
//   conduction: the cutters are fixed-temperature walls conducting into the balls they touch,
//               in real time during the cut (reading (a); no heat without cutter.temperature_C);
//   dwell:      the cutters rest on the rock as heat sources for a stated time before the cut,
//               mechanics frozen, then cut as in reading (a) (reading (b),
//               scenarios/cutting/cutter_dwell.hpp);
//   zone:       a heated zone prescribed along every track and its thermal strains applied
//               before the cut (reading (c), scenarios/cutting/heated_zone.hpp).
#include "io/config.hpp"

namespace rockdem {

enum class CutHeating { kConduction, kDwell, kZone };

CutHeating read_cut_heating(Config& cfg);
const char* cut_heating_name(CutHeating h);

}  // namespace rockdem

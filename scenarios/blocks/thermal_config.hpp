#pragma once
// Reading [thermal] (conduction and expansion, physics.md §8-9) and [thermal_law] (the
// temperature-dependent law, core/thermal_law.hpp) into the engine's settings.
#include "core/thermal.hpp"
#include "core/thermal_law.hpp"
#include "io/config.hpp"

namespace rockdem {

ThermalParams read_thermal_params(Config& cfg);
// thermal_law.name (default "none") and its parameters thermal_law.<param>.
ThermalLaw read_thermal_law(Config& cfg);

}  // namespace rockdem

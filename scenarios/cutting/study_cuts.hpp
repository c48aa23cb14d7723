#pragma once
// The study's own cutting results (Pan et al. 2024, Table 6) at a cut's penetration and
// spacing, printed beside the simulated forces: the published figure a cut compares with.
#include <string>

#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

// A markdown table of the Table 6 runs at this penetration and spacing [m] (empty when the
// design has none), and the same as JSON.
std::string study_cuts_markdown(double penetration, double spacing);
Json study_cuts_json(double penetration, double spacing);

}  // namespace rockdem

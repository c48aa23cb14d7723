#pragma once
// Reading (b) of the hot cutter (docs/cutting.md, "Heat: the three readings"): before the cut,
// the cutters rest on the rock at their tip temperature for a stated time, conducting into
// the balls they touch through the wall pipes while the mechanics is frozen (physics.md §8.5
// (a) and §8.6: a thermal-only stage of the physical heating time, then the thermal strains
// applied quasi-statically, then the cut). The cutters rest on their tracks at one travel of
// their centres past the entry face with their tips a stated depth below the rock surface, so
// that the balls of the top layer under the tip touch them (a wall pipe per ball whose surface
// the mesh reaches: conduction does not need the indentation to be made mechanically, and the
// mechanics is frozen meanwhile). Before the strains are applied the cutters go back to the
// start of their tracks (the rock expands free of them) and the cut proceeds with them still
// hot, conducting in real time as in reading (a).
#include <optional>

#include "parallel/engine.hpp"
#include "scenarios/blocks/scenario_run.hpp"
#include "scenarios/cutting/cutter_set.hpp"
#include "scenarios/cutting/thermal_strain_steps.hpp"

namespace rockdem {

struct CutterDwellSettings {
  double time = 0.0;                 // t_d, how long the cutters rest on the rock [s]
  std::optional<double> travel;      // where: the centres' travel past the entry face [m] (none: the caller's default)
  double depth = 0.0;                // the tips below the rock surface [m]
  double rock_temperature = 298.15;  // T0 [K], to count the heated balls
  StrainSteps strains;
};

struct CutterDwellOutcome {
  double travel = 0;  // where the cutters rested [m]
  double time = 0;    // conduction time [s]
  long thermal_steps = 0;
  double thermal_dt = 0;  // the thermal step used [s]
  long wall_pipes = 0;    // balls touching a cutter at the last conduction pass
  double heat_in = 0;     // heat the cutters gave the rock [J]
  double heat_gain = 0;   // the rock's heat content sum M c_v T after the conduction less before [J]
  long heated = 0;        // balls more than 1 K above T0
  double t_max = 0;       // [K]
  double reach = 0;       // largest horizontal distance of a heated ball from a resting cutter's centre [m]
  long broken_tension = 0, broken_shear = 0;  // bonds broken by the strains
  long mech_steps = 0;
};

// The dwell at cut time t_pose (the cutters' pose on their tracks; CutterSet::place), raised by
// `lift` [m] (the tips s.depth below the surface); s.travel is the travel that pose stands for. Collective; the same on any rank count up to round-off (the conduction sums over
// pipes in another order). The cutters must be fixed-temperature walls.
CutterDwellOutcome dwell_cutters(Engine& e, CutterSet& cutters, double t_pose, double lift,
                                 const CutterDwellSettings& s);

Json cutter_dwell_json(const CutterDwellOutcome& o, const CutterDwellSettings& s);

// The [cut] keys of the dwell: cut.dwell_time (required), cut.dwell_travel, cut.dwell_depth
// (default `default_depth`), cut.dwell_increments, cut.dwell_relax_steps; without a tip
// temperature the dwell is refused, naming cutter.temperature_C.
CutterDwellSettings read_cutter_dwell_settings(Config& cfg, double rock_temperature,
                                               std::optional<double> tip_temperature, double default_depth);

}  // namespace rockdem

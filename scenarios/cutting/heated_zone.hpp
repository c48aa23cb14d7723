#pragma once
// Reading (c) of the hot cutter (docs/cutting.md, "Heat: the three readings"): a heated zone
// prescribed along every cutter track before the cut. In the 0.2 s of a cut heat reaches only
// sqrt(kappa t) ~ 0.2 mm into the rock, so conduction in real time (reading (a)) cannot give
// the temperature effects the study measures; here the rock under each track is instead given
// the temperature of a surface held at the tip temperature for a stated heating time t_h, and
// the thermal strains of that field are applied quasi-statically, as the furnace does
// (scenarios/blocks/furnace.hpp), so the block is pre-stressed, and cracked where the strains
// demand it, before the cutters start.
//
// The field (docs/cutting.md): for a track along x at y = y_k on the surface z = z_s, a ball
// at depth d = z_s - z and lateral distance e = |y - y_k| has
//   T = T0 + (T_tip - T0) f,   f = erfc(d / L) erfc(max(e - w/2, 0) / L),   L = 2 sqrt(kappa t_h)
// (the 1-D conduction into a semi-infinite solid whose surface is held at T_tip from t = 0,
// Carslaw & Jaeger 1959, Conduction of Heat in Solids, ch. 2, under a strip of the tip width
// w, and the same decay sideways beyond the strip's edges). With several tracks a ball takes
// the hottest of their fields.
#include <optional>
#include <span>
#include <vector>

#include "core/vec.hpp"
#include "io/config.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

struct HeatedZoneSettings {
  double rock_temperature = 298.15;  // T0, the block before heating [K]
  double tip_temperature = 298.15;   // T_tip, the surface under the strip [K]
  double tip_width = 0.020;          // w, the width of the heated strip [m]
  double time = 0.0;                 // t_h, how long the surface is held at T_tip [s]
  // kappa = k / (rho c)_bulk [m^2/s]: what the heat scenario measures with the study's pipe
  // resistance (physics.md §8.4); a sandstone has 1-2.5e-6 (§8.7).
  double diffusivity = 2.4e-7;
  long increments = 20;       // equal strain increments, each followed by a relaxation
  long relax_steps = 1000;    // most mechanical steps after each increment
  long relax_min = 50;        // fewest
  double relax_ratio = 1e-3;  // unbalanced-force ratio that ends a relaxation early
  // L = 2 sqrt(kappa t_h) [m]: f = erfc(1) ~ 0.16 at this depth under the strip.
  double diffusion_length() const;
};

// f of one track at depth d [m] below the surface and lateral distance e [m] from the track
// (either sign), the strip's half-width h = w/2 and L = 2 sqrt(kappa t_h); d < 0 counts as 0.
// In [0, 1]; 1 everywhere when L is infinite, 0 off the surface when L is 0.
double heated_zone_profile(double depth, double lateral, double half_width, double diffusion_length);

// T of a ball at x under tracks along x at the y positions `tracks` on the surface z = surface
// (the hottest track's field).
double heated_zone_temperature(const Vec3& x, std::span<const double> tracks, double surface,
                               const HeatedZoneSettings& s);

// What the heating did, over all ranks.
struct HeatedZoneOutcome {
  long heated = 0;                            // balls more than 1 K above T0
  double t_max = 0, t_mean = 0;               // over all balls [K]
  double t_mean_heated = 0;                   // over the heated balls [K] (T0 when none)
  long broken_tension = 0, broken_shear = 0;  // bonds broken by the heating
  long increments = 0, mech_steps = 0;
  double diffusion_length = 0;  // L [m]
};

// Sets the owned balls' temperatures from the field, then applies their thermal strains in
// s.increments equal increments, each followed by up to s.relax_steps mechanical steps (ending
// early, after s.relax_min, once the unbalanced-force ratio is below s.relax_ratio). The walls
// and hooks are the caller's: a confining servo registered on the engine keeps working during
// the relaxations. In-step conduction is switched off meanwhile (its expansion would apply the
// whole field at once) and restored afterwards. The bonds broken stay in the engine's break
// list for the caller's crack log. Collective; the same on any rank count (temperatures are a
// function of the position, the ghosts' are forwarded by Engine::apply_thermal_strains).
// Expects no pending thermal strain (T = temp_ref) before the call.
HeatedZoneOutcome apply_heated_zone(Engine& e, std::span<const double> tracks, double surface,
                                    const HeatedZoneSettings& s);

Json heated_zone_json(const HeatedZoneOutcome& o, const HeatedZoneSettings& s);

// The [cut] keys of the heated zone: cut.zone_time (required), cut.zone_diffusivity,
// cut.zone_increments, cut.zone_relax_steps. T0, T_tip and w come from the caller
// (particles.temperature, cutter.temperature_C, cutter.tip_width); without a tip temperature
// the zone is refused, naming cutter.temperature_C.
HeatedZoneSettings read_heated_zone_settings(Config& cfg, double rock_temperature,
                                             std::optional<double> tip_temperature, double tip_width);

}  // namespace rockdem

#include "scenarios/cutting/cutter_dwell.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "io/log.hpp"

namespace rockdem {

namespace {

// Heated balls (> T0 + 1 K): how many, and the farthest from a resting cutter's centre in the
// horizontal plane (collective).
void heated_extent(Engine& e, const CutterSet& cutters, double t0, CutterDwellOutcome& o) {
  const ParticleStore& p = e.particles();
  std::vector<Vec3> centres;
  for (int k = 0; k < cutters.size(); ++k) {
    const MeshWall& m = std::get<MeshWall>(e.walls()[cutters.wall(k)].shape);
    centres.push_back(m.position);
  }
  double heated = 0.0, reach = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i) {
    if (p.temp[i] <= t0 + 1.0) continue;
    heated += 1.0;
    double d = std::numeric_limits<double>::infinity();
    for (const Vec3& c : centres) d = std::min(d, std::hypot(p.x[i].x() - c.x(), p.x[i].y() - c.y()));
    reach = std::max(reach, d);
  }
  o.heated = std::lround(e.comm().sum(heated));
  o.reach = e.comm().max(reach);
}

}  // namespace

CutterDwellOutcome dwell_cutters(Engine& e, CutterSet& cutters, double t_pose, double lift,
                                 const CutterDwellSettings& s) {
  const ThermalCouplingPause coupling(e);
  CutterDwellOutcome o;
  o.travel = s.travel.value_or(0.0);
  const GlobalStats g0 = e.stats();
  const std::size_t n = static_cast<std::size_t>(cutters.size());
  cutters.set_servo_state({std::vector<double>(n, lift), std::vector<double>(n, 0.0)});
  cutters.place(t_pose);
  e.request_rebuild();
  // Conduction alone: no step, so no ball moves while the heat flows.
  const double content0 = e.thermal_stats().heat_content;
  // The stable step (thermal.dt_safety of the critical one) but at least kMinSteps over the
  // dwell: a dwell shorter than a few critical steps would otherwise heat only the touching balls.
  constexpr double kMinSteps = 50.0;
  o.thermal_dt = std::min(e.thermal_timestep(), s.time / kMinSteps);
  while (o.time < s.time * (1.0 - 1e-12)) {
    const double dt = std::min(o.thermal_dt, s.time - o.time);
    e.thermal_step(dt);
    o.time += dt;
    ++o.thermal_steps;
    double q = 0.0;
    for (int k = 0; k < cutters.size(); ++k) q += e.walls()[cutters.wall(k)].heat_flow;
    o.heat_in += q * dt;
  }
  const ThermalStats ts = e.thermal_stats();
  o.wall_pipes = ts.wall_pipes;
  o.heat_gain = ts.heat_content - content0;
  heated_extent(e, cutters, s.rock_temperature, o);
  o.t_max = ts.t_max;
  // The cutters back to the start of their tracks: the strains relax without them.
  cutters.set_servo_state({std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)});
  cutters.place(0.0);
  e.request_rebuild();
  o.mech_steps = apply_strains_in_steps(e, s.strains);
  const GlobalStats g1 = e.stats();
  o.broken_tension = g1.broken_tension - g0.broken_tension;
  o.broken_shear = g1.broken_shear - g0.broken_shear;
  log::info(
      "cutter dwell: {} cutter(s) resting at travel {:.1f} mm, {:.3g} mm deep, for {:.4g} s ({} thermal steps of {:.3g} s): "
      "{:.4g} J into the rock through {} ball contacts; {} balls above T0 + 1 K, the farthest {:.1f} mm from a "
      "cutter's centre, T max {:.2f} K; {} strain increments, {} mechanical steps, bonds broken {} tension + {} shear",
      cutters.size(), o.travel * 1e3, s.depth * 1e3, o.time, o.thermal_steps, o.thermal_dt, o.heat_in, o.wall_pipes,
      o.heated, o.reach * 1e3, o.t_max, s.strains.increments, o.mech_steps, o.broken_tension, o.broken_shear);
  return o;
}

Json cutter_dwell_json(const CutterDwellOutcome& o, const CutterDwellSettings& s) {
  return {{"dwell_time_s", s.time},
          {"travel_m", o.travel},
          {"depth_m", s.depth},
          {"thermal_steps", o.thermal_steps},
          {"thermal_dt_s", o.thermal_dt},
          {"touching_balls", o.wall_pipes},
          {"heat_in_J", o.heat_in},
          {"heat_gain_J", o.heat_gain},
          {"heated_balls", o.heated},
          {"T_max_K", o.t_max},
          {"reach_m", o.reach},
          {"broken_tension", o.broken_tension},
          {"broken_shear", o.broken_shear},
          {"strain_increments", s.strains.increments},
          {"mech_steps", o.mech_steps}};
}

CutterDwellSettings read_cutter_dwell_settings(Config& cfg, double rock_temperature,
                                               std::optional<double> tip_temperature, double default_depth) {
  if (!tip_temperature)
    throw ConfigError(fmt::format(
        "{}: key 'cut.heating' = \"dwell\": the cutters dwell at their temperature: give cutter.temperature_C",
        cfg.source()));
  CutterDwellSettings d;
  d.rock_temperature = rock_temperature;
  d.time = cfg.require_double("cut.dwell_time", Range::positive());
  if (cfg.has("cut.dwell_travel")) d.travel = cfg.get_double("cut.dwell_travel", 0.0, Range::non_negative());
  d.depth = cfg.get_double("cut.dwell_depth", default_depth, Range::positive());
  d.strains.increments = cfg.get_int("cut.dwell_increments", d.strains.increments, {1.0, std::nullopt});
  d.strains.relax_steps = cfg.get_int("cut.dwell_relax_steps", d.strains.relax_steps, Range::non_negative());
  return d;
}

}  // namespace rockdem

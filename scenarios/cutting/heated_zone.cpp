#include "scenarios/cutting/heated_zone.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "io/log.hpp"
#include "scenarios/cutting/thermal_strain_steps.hpp"

namespace rockdem {

double HeatedZoneSettings::diffusion_length() const { return 2.0 * std::sqrt(diffusivity * time); }

double heated_zone_profile(double depth, double lateral, double half_width, double diffusion_length) {
  const double d = std::max(depth, 0.0);
  const double l = std::max(std::abs(lateral) - half_width, 0.0);
  // L = 0: only the strip's surface itself is at the tip temperature (erfc(0) = 1).
  if (diffusion_length <= 0.0) return (d == 0.0 && l == 0.0) ? 1.0 : 0.0;
  return std::erfc(d / diffusion_length) * std::erfc(l / diffusion_length);
}

double heated_zone_temperature(const Vec3& x, std::span<const double> tracks, double surface,
                               const HeatedZoneSettings& s) {
  const double length = s.diffusion_length();
  double f = 0.0;
  for (double y : tracks) f = std::max(f, heated_zone_profile(surface - x.z(), x.y() - y, 0.5 * s.tip_width, length));
  return s.rock_temperature + (s.tip_temperature - s.rock_temperature) * f;
}

HeatedZoneOutcome apply_heated_zone(Engine& e, std::span<const double> tracks, double surface,
                                    const HeatedZoneSettings& s) {
  const ThermalCouplingPause coupling(e);
  HeatedZoneOutcome out;
  out.diffusion_length = s.diffusion_length();
  const GlobalStats g0 = e.stats();
  ParticleStore& p = e.particles();
  for (std::size_t i = 0; i < p.n_owned; ++i) p.temp[i] = heated_zone_temperature(p.x[i], tracks, surface, s);
  // The temperatures stay at the field; the strains follow in equal shares of what is left.
  out.mech_steps = apply_strains_in_steps(e, {s.increments, s.relax_steps, s.relax_min, s.relax_ratio});
  out.increments = std::max(1L, s.increments);
  const GlobalStats g1 = e.stats();
  out.broken_tension = g1.broken_tension - g0.broken_tension;
  out.broken_shear = g1.broken_shear - g0.broken_shear;
  const ThermalStats ts = e.thermal_stats();
  out.t_max = ts.t_max;
  out.t_mean = ts.t_mean;
  double heated = 0.0, sum = 0.0;
  for (std::size_t i = 0; i < p.n_owned; ++i)
    if (p.temp[i] > s.rock_temperature + 1.0) heated += 1.0, sum += p.temp[i];
  std::vector<double> buf = {heated, sum};
  e.comm().sum_in_place(buf);
  out.heated = std::lround(buf[0]);
  out.t_mean_heated = buf[0] > 0.0 ? buf[1] / buf[0] : s.rock_temperature;
  log::info(
      "heated zone: {} track(s), tip {:.2f} K over {:.3g} s at kappa {:.3g} m^2/s (L = 2 sqrt(kappa t_h) = {:.3g} "
      "mm): {} balls above T0 + 1 K (mean {:.2f} K), T max {:.2f} K, mean {:.2f} K; {} strain increments, {} "
      "mechanical steps, bonds broken {} tension + {} shear",
      tracks.size(), s.tip_temperature, s.time, s.diffusivity, out.diffusion_length * 1e3, out.heated,
      out.t_mean_heated, out.t_max, out.t_mean, out.increments, out.mech_steps, out.broken_tension, out.broken_shear);
  return out;
}

Json heated_zone_json(const HeatedZoneOutcome& o, const HeatedZoneSettings& s) {
  return {{"tip_temperature_K", s.tip_temperature},
          {"rock_temperature_K", s.rock_temperature},
          {"strip_width_m", s.tip_width},
          {"heating_time_s", s.time},
          {"diffusivity_m2_s", s.diffusivity},
          {"diffusion_length_m", o.diffusion_length},
          {"heated_balls", o.heated},
          {"T_max_K", o.t_max},
          {"T_mean_K", o.t_mean},
          {"T_mean_heated_K", o.t_mean_heated},
          {"broken_tension", o.broken_tension},
          {"broken_shear", o.broken_shear},
          {"strain_increments", o.increments},
          {"mech_steps", o.mech_steps}};
}

HeatedZoneSettings read_heated_zone_settings(Config& cfg, double rock_temperature,
                                             std::optional<double> tip_temperature, double tip_width) {
  HeatedZoneSettings z;
  if (!tip_temperature)
    throw ConfigError(
        fmt::format("{}: key 'cut.heating' = \"zone\": the heated zone is at the cutter's temperature: give "
                    "cutter.temperature_C",
                    cfg.source()));
  z.rock_temperature = rock_temperature;
  z.tip_temperature = *tip_temperature;
  z.tip_width = tip_width;
  z.time = cfg.require_double("cut.zone_time", Range::positive());
  z.diffusivity = cfg.get_double("cut.zone_diffusivity", z.diffusivity, Range::positive());
  z.increments = cfg.get_int("cut.zone_increments", z.increments, {1.0, std::nullopt});
  z.relax_steps = cfg.get_int("cut.zone_relax_steps", z.relax_steps, Range::non_negative());
  return z;
}

}  // namespace rockdem

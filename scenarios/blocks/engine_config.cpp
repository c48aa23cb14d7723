#include "scenarios/blocks/engine_config.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/rng.hpp"
#include "scenarios/blocks/thermal_config.hpp"

namespace rockdem {

double ParticleSpec::radius_of(std::uint64_t seed, std::int64_t gid) const {
  return radius_min + (radius_max - radius_min) * rng::uniform(seed, static_cast<std::uint64_t>(gid), 0);
}

double ParticleSpec::mean_volume() const {
  // E[r^3] for r ~ U[a, b] is (b^4 - a^4) / (4 (b - a)).
  const double a = radius_min, b = radius_max;
  const double r3 = (b > a) ? (b * b * b * b - a * a * a * a) / (4.0 * (b - a)) : a * a * a;
  return 4.0 / 3.0 * std::numbers::pi * r3;
}

ParticleSpec read_particle_spec(Config& cfg) {
  ParticleSpec s;
  s.radius_min = cfg.get_double("particles.radius_min", s.radius_min, Range::positive());
  s.radius_max = cfg.get_double("particles.radius_max", s.radius_max, Range::positive());
  if (s.radius_max < s.radius_min)
    throw ConfigError(fmt::format("{}: key 'particles.radius_max' = {}: must be >= particles.radius_min = {}",
                                  cfg.source(), s.radius_max, s.radius_min));
  s.density = cfg.get_double("particles.density", s.density, Range::positive());
  s.temperature = cfg.get_double("particles.temperature", s.temperature, Range::positive());
  return s;
}

EngineSettings read_engine_settings(Config& cfg) {
  EngineSettings s;
  auto& c = s.contact;
  const std::string mode = cfg.get_choice("contact.stiffness", "emod", {"emod", "fixed"});
  c.use_emod = (mode == "emod");
  if (c.use_emod) {
    c.emod = cfg.get_double("contact.emod", 1.2e9, Range::positive());
    c.kratio = cfg.get_double("contact.kratio", 1.0, Range::positive());
  } else {
    c.kn = cfg.get_double("contact.kn", 1.0e6, Range::positive());
    c.ks = cfg.get_double("contact.ks", c.kn, Range::positive());
  }
  c.fric = cfg.get_double("contact.fric", 0.5, Range::non_negative());
  c.beta_n = cfg.get_double("contact.damp_normal", 0.0, Range::between(0.0, 1.0));
  c.beta_s = cfg.get_double("contact.damp_shear", 0.0, Range::between(0.0, 1.0));
  s.motion.local_damping = cfg.get_double("motion.local_damping", 0.7, Range::between(0.0, 1.0));
  s.motion.gravity = cfg.get_vec3("motion.gravity", Vec3::Zero());
  s.skin = cfg.get_double("engine.skin", 1.0e-4, Range::positive());
  s.dt = cfg.get_double("engine.dt", 0.0, Range::non_negative());
  s.dt_safety = cfg.get_double("engine.dt_safety", 0.8, {0.0, 1.0, false, true});
  s.dt_max = cfg.get_double("engine.dt_max", 1.0e-5, Range::positive());
  s.rebalance_threshold = cfg.get_double("engine.rebalance_threshold", 1.2, {1.0, std::nullopt, false, true});
  s.rebalance_every = static_cast<int>(cfg.get_int("engine.rebalance_every", 20, Range::non_negative()));
  s.thermal = read_thermal_params(cfg);
  s.thermal_law = read_thermal_law(cfg);
  return s;
}

}  // namespace rockdem

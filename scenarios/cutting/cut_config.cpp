#include "scenarios/cutting/cut_config.hpp"

#include <fmt/format.h>

#include "scenarios/blocks/material_config.hpp"
#include "scenarios/blocks/study_reference.hpp"

namespace rockdem {

namespace {

CutSettings read_cut(Config& cfg, const PackSettings& pack, double radius_max) {
  CutSettings c;
  c.cutters = static_cast<int>(cfg.get_int("cut.cutters", c.cutters, {1.0, 16.0}));
  c.spacing = cfg.get_double("cut.spacing", c.spacing, Range::positive());
  c.speed = cfg.get_double("cut.speed", c.speed, Range::positive());
  c.penetration = cfg.get_double("cut.penetration", c.penetration, Range::positive());
  // The discs start one largest radius outside the entry face: this travel brings their fronts
  // to the far face, the end of the steady window.
  c.length = cfg.get_double("cut.length", pack.size.x() + radius_max, Range::positive());
  c.force_control = cfg.get_choice("cut.control", "penetration", {"penetration", "force"}) == "force";
  if (c.force_control) {
    c.normal_force = cfg.require_double("cut.normal_force", Range::positive());
    c.force_alpha = cfg.get_double("cut.force_servo_alpha", c.force_alpha, {0.0, 1.0, false, true});
    c.force_vmax = cfg.get_double("cut.force_servo_vmax", c.force_vmax, Range::positive());
  }
  c.confinement = cfg.get_double("cut.confinement", c.confinement, Range::non_negative());
  c.servo_alpha = cfg.get_double("cut.servo_alpha", c.servo_alpha, {0.0, 1.0, false, true});
  c.servo_vmax = cfg.get_double("cut.servo_vmax", c.servo_vmax, Range::positive());
  c.hold_end_faces = cfg.get_choice("cut.end_walls", "held", {"held", "servo"}) == "held";
  c.relax_steps = cfg.get_int("cut.relax_steps", c.relax_steps, Range::non_negative());
  c.settle_steps = cfg.get_int("cut.settle_steps", c.settle_steps, Range::non_negative());
  c.record_every = cfg.get_int("cut.record_every", c.record_every, {1.0, std::nullopt});
  c.output_every = pack.output_every;
  c.progress_seconds = pack.progress_seconds;
  return c;
}

CutterSettings read_cutter(Config& cfg) {
  CutterSettings c;
  CutterProfile& p = c.profile;
  p.diameter = cfg.get_double("cutter.diameter", p.diameter, Range::positive());
  p.tip_width = cfg.get_double("cutter.tip_width", p.tip_width, Range::positive());
  p.total_width = cfg.get_double("cutter.total_width", p.total_width, Range::positive());
  p.flank_angle_deg = cfg.get_double("cutter.flank_angle_deg", p.flank_angle_deg, {0.0, 90.0, true, false});
  p.edge_radius = cfg.get_double("cutter.edge_radius", p.edge_radius, Range::non_negative());
  p.ring_height = cfg.get_double("cutter.ring_height", p.ring_height, Range::positive());
  p.segments_around = static_cast<int>(cfg.get_int("cutter.segments_around", p.segments_around, {8.0, 1e6}));
  p.segments_across = static_cast<int>(cfg.get_int("cutter.segments_across", p.segments_across, {4.0, 1e5}));
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(fmt::format("{}: table [cutter]: {}", cfg.source(), e.what()));
  }
  c.stl = cfg.get_string("cutter.stl", "");
  c.stl_scale = cfg.get_double("cutter.stl_scale", c.stl_scale, Range::positive());
  c.fric = cfg.get_double("cutter.fric", c.fric, Range::non_negative());
  if (cfg.has("cutter.temperature_C"))
    c.temperature = cfg.get_double("cutter.temperature_C", 25.0, {-273.0, 3000.0}) + 273.15;
  return c;
}

CsmInput read_csm(Config& cfg) {
  CsmInput c;
  c.ucs = cfg.get_double("csm.ucs", study_reference().table1.ucs_mpa.lab * 1e6, Range::positive());
  c.tensile = cfg.get_double("csm.tensile_strength", c.tensile, Range::positive());
  c.constant = cfg.get_double("csm.constant", c.constant, Range::positive());
  c.psi = cfg.get_double("csm.psi", c.psi, {-1.0, 1.0, false, true});
  return c;
}

}  // namespace

CuttingSetup read_cutting_setup(Config& cfg, std::uint64_t seed) {
  CuttingSetup s;
  s.spec = read_particle_spec(cfg);
  s.engine = read_engine_settings(cfg);
  s.pack = read_pack_settings(cfg);
  if (s.pack.shape != Container::Shape::kBox)
    throw ConfigError(
        fmt::format("{}: key 'specimen.shape': the cutting scenario cuts a block: give \"box\" "
                    "(and specimen.size = [length along the cut, width, height])",
                    cfg.source()));
  s.bond = read_bond_params(cfg, seed);
  s.genesis = read_genesis_moduli(cfg, s.engine);
  s.mass_scale = cfg.get_double("cut.mass_scale", 1.0, {1.0, std::nullopt});
  s.heat_capacity = read_heat_capacity(cfg, s.spec.density);
  s.cut = read_cut(cfg, s.pack, s.spec.radius_max);
  s.cutter = read_cutter(cfg);
  s.csm = read_csm(cfg);
  if (s.cut.penetration >= 0.5 * s.cutter.profile.diameter)
    throw ConfigError(fmt::format("{}: key 'cut.penetration' = {}: must be below the cutter radius {}", cfg.source(),
                                  s.cut.penetration, 0.5 * s.cutter.profile.diameter));
  const double outer = 0.5 * (s.cut.cutters - 1) * s.cut.spacing + 0.5 * s.cutter.profile.tip_width;
  if (outer > 0.5 * s.pack.size.y())
    throw ConfigError(
        fmt::format("{}: key 'cut.spacing': {} cutters at spacing {} m (tip width {} m) do not fit on the "
                    "block's width {} m (specimen.size y)",
                    cfg.source(), s.cut.cutters, s.cut.spacing, s.cutter.profile.tip_width, s.pack.size.y()));
  if (s.cut.penetration >= s.pack.size.z())
    throw ConfigError(fmt::format("{}: key 'cut.penetration' = {}: must be below the block height {}", cfg.source(),
                                  s.cut.penetration, s.pack.size.z()));
  return s;
}

}  // namespace rockdem

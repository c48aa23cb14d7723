#include "scenarios/blocks/lab.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/log.hpp"
#include "scenarios/blocks/material_config.hpp"
#include "scenarios/blocks/study_reference.hpp"

namespace rockdem {

LabSetup read_lab_setup(Config& cfg, std::uint64_t seed) {
  LabSetup s;
  s.spec = read_particle_spec(cfg);
  s.engine = read_engine_settings(cfg);
  s.pack = read_pack_settings(cfg);
  s.micro.bond = read_bond_params(cfg, seed);
  s.micro.emod = s.engine.contact.emod;
  s.micro.kratio = s.engine.contact.kratio;
  s.micro.fric = s.engine.contact.fric;
  s.confinements = cfg.get_double_list("test.confinements", {0.0}, Range::non_negative());
  if (s.confinements.empty())
    throw ConfigError(fmt::format("{}: key 'test.confinements': give at least one value", cfg.source()));
  auto& l = s.loading;
  l.platen_velocity = cfg.get_double("test.platen_velocity", l.platen_velocity, Range::positive());
  l.ramp_crossings = cfg.get_double("test.platen_ramp_crossings", l.ramp_crossings, Range::non_negative());
  l.ramp_steps = cfg.get_int("test.platen_ramp_steps", l.ramp_steps, Range::non_negative());
  l.post_peak_fraction = cfg.get_double("test.post_peak_fraction", l.post_peak_fraction, {0.0, 1.0, false, false});
  l.max_strain = cfg.get_double("test.max_strain", l.max_strain, Range::positive());
  l.record_every = cfg.get_int("test.record_every", l.record_every, {1.0, std::nullopt});
  l.max_steps = cfg.get_int("test.max_steps", l.max_steps, {1.0, std::nullopt});
  l.confine_tol = cfg.get_double("test.confine_tolerance", l.confine_tol, Range::positive());
  l.confine_steps_max = cfg.get_int("test.confine_steps_max", l.confine_steps_max, Range::non_negative());
  l.seating_stress = s.pack.stress > 0.0 ? s.pack.stress : l.seating_stress;
  l.release_limit = cfg.get_double("test.release_limit", std::max(l.release_limit, 10.0 * l.seating_stress),
                                   Range::positive());
  if (l.release_limit <= l.seating_stress)
    throw ConfigError(
        fmt::format("{}: key 'test.release_limit': {:.4g} Pa must exceed the seating stress "
                    "pack.stress = {:.4g} Pa that a UCS test unloads to",
                    cfg.source(), l.release_limit, l.seating_stress));
  l.unload_steps_max = cfg.get_int("test.unload_steps_max", l.unload_steps_max, {1.0, std::nullopt});
  l.servo_alpha = cfg.get_double("test.servo_alpha", l.servo_alpha, {0.0, 1.0, false, true});
  // The lateral wall must keep up with the dilation after the peak: its radial velocity is
  // -(eps_r / eps_a) v_platen D / H, and eps_r / eps_a reaches ~3 there; a cap of 0.05 m/s
  // lets sigma3 overshoot by 10 % at the peak of the 50 x 100 mm specimen at 0.075 m/s.
  const double vmax_default = std::max(l.servo_vmax, 10.0 * l.platen_velocity * s.pack.size.x() / s.pack.size.z());
  l.servo_vmax = cfg.get_double("test.servo_vmax", vmax_default, Range::positive());
  l.unload_vmax = cfg.get_double("test.unload_vmax", l.platen_velocity, Range::positive());
  l.ratio_warn = cfg.get_double("test.ratio_warn", l.ratio_warn, Range::positive());
  l.progress_seconds = cfg.get_double("output.progress_seconds", l.progress_seconds, Range::positive());
  s.genesis = read_genesis_moduli(cfg, s.engine);
  s.regenesis_factor = cfg.get_double("pack.regenesis_factor", s.regenesis_factor, {1.0, std::nullopt, false});
  s.relax_steps = cfg.get_int("test.relax_steps", s.relax_steps, Range::non_negative());
  s.mass_scale = cfg.get_double("test.mass_scale", 1.0, {1.0, std::nullopt});
  s.heat_capacity = read_heat_capacity(cfg, s.spec.density);
  return s;
}

const LoadingResult* LabOutcome::ucs() const {
  for (const auto& t : tests)
    if (t.sigma3 == 0.0) return &t;
  return nullptr;
}

Lab::Lab(RunContext& ctx, const LabSetup& setup, StageLog* log) : ctx_(ctx), setup_(setup), log_(log) {
  EngineSettings es = setup.engine;
  es.contact.fric = setup.genesis.fric;  // frictionless genesis (by default)
  es.radius_hint = setup.spec.radius_max;
  engine_ = std::make_unique<Engine>(ctx.comm, es);
  box_ = std::make_unique<Container>(*engine_, setup.pack.shape, setup.pack.size, setup.pack.wall_fric);
  genesis_ = std::make_unique<SpecimenGenesis>(ctx, *engine_, *box_,
                                               GenesisSetup{setup.spec, setup.pack, setup.genesis.emod,
                                                            setup.mass_scale, setup.heat_capacity},
                                               setup.genesis.for_emod, log);
}

void Lab::set_material_laws(const MicroParams& m) {
  LinearContactParams law = engine_->settings().contact;
  law.emod = m.emod;
  law.kratio = m.kratio;
  law.fric = m.fric;
  engine_->set_contact_law(law);
}

namespace {

Json bond_json(const LabOutcome& o, double skin) {
  return {{"particles", o.particles},
          {"bonds", o.bonds},
          {"porosity", o.porosity},
          {"locked_in_stress", o.locked_in_stress},
          {"skin", skin}};
}

}  // namespace

LabOutcome Lab::bond(const MicroParams& m, const std::string& session) {
  Engine& e = *engine_;
  // The packing's overlaps lock in pack.stress only with the modulus it was made for; a
  // very different E* (the first calibration step is often x30) needs a new genesis, as in
  // PFC where each material is made with its own stiffness.
  const double f = m.emod / genesis_->packed_for_emod();
  if (f > setup_.regenesis_factor || f < 1.0 / setup_.regenesis_factor) genesis_->remake(m.emod);
  set_material_laws(m);  // the bond law comes with the bonds (install_bonds)
  LabOutcome out;
  const std::string stage = "bond" + session;
  if (const Json* done = log_ ? log_->finished(stage) : nullptr) {
    e.set_bond_law(m.bond);
    e.set_skin(done->at("skin").get<double>());
    out.particles = done->at("particles").get<long>();
    out.bonds = done->at("bonds").get<long>();
    out.porosity = done->at("porosity").get<double>();
    out.locked_in_stress = done->at("locked_in_stress").get<double>();
    return out;
  }
  genesis_->restore();
  out.locked_in_stress = genesis_->locked_in_stress(m.emod);
  e.step();  // rebuild: stiffnesses from the deformability method with the new moduli
  out.bonds = e.install_bonds(m.bond);
  e.request_rebuild();
  e.run(setup_.relax_steps);
  const GlobalStats g = e.stats();
  out.particles = g.particles;
  out.porosity = box_->measure(e, g.ball_volume).porosity;
  log::info(
      "specimen: {} particles, porosity {:.4f}, {} bonds ({:.2f} per particle), locked-in stress {:.3g} kPa, "
      "dt {:.3e} s",
      out.particles, out.porosity, out.bonds, 2.0 * out.bonds / std::max(1L, out.particles), out.locked_in_stress / 1e3,
      e.dt());
  if (log_) log_->finish(stage, bond_json(out, e.settings().skin));
  return out;
}

LabOutcome Lab::run(const MicroParams& m, CsvWriter& curves, CsvWriter& cracks, int first_test,
                    const Conditioning& condition, const std::vector<double>& confinements,
                    const std::string& session) {
  const std::vector<double>& conf = confinements.empty() ? setup_.confinements : confinements;
  Engine& e = *engine_;
  LabOutcome out = bond(m, session);
  const std::string conditioned = "condition" + session;
  const bool done_before = log_ && log_->finished(conditioned);
  if (condition) condition(e, *box_);
  if (!done_before) {
    if (log_) {
      log_->save_specimen("bonded" + session, e);
      log_->finish(conditioned, Json::object());
    }
  }
  const SpecimenState bonded = log_ ? SpecimenState{} : SpecimenState::save(e);
  std::vector<double> s3, s1;
  for (std::size_t t = 0; t < conf.size(); ++t) {
    const int idx = first_test + static_cast<int>(t);
    const std::string stage = fmt::format("test{}", idx);
    LoadingResult r;
    if (const Json* done = log_ ? log_->finished(stage) : nullptr) {
      r = loading_result_from_json(*done);
    } else {
      const bool resuming = log_ && log_->resuming(stage);
      // Every test starts from the bonded (conditioned) specimen; the first finds it in the
      // engine unless a restart skipped what made it.
      if (!resuming && (t > 0 || done_before)) (log_ ? log_->specimen("bonded" + session, e) : bonded).load(e);
      r = run_loading_test(e, *box_, conf[t], setup_.spec.radius_max, setup_.loading, idx, curves, cracks, log_);
      if (log_) log_->finish(stage, loading_result_json(r));
    }
    log::info(
        "test {}: sigma3 = {:.3g} MPa: peak {:.4g} MPa at strain {:.4g}, E_t50 {:.4g} GPa, E_s50 {:.4g} GPa, "
        "nu {:.3f} (surface gauge {:.3f}{}), cracks {} tension + {} shear, {} steps",
        idx, r.sigma3 / 1e6, r.elastic.peak / 1e6, r.elastic.peak_strain, r.elastic.e_tangent / 1e9,
        r.elastic.e_secant / 1e9, r.elastic.poisson, r.elastic.poisson_surface,
        r.sigma3 > 0.0 ? fmt::format(", wall {:.3f}", r.elastic.poisson_wall) : "", r.cracks_tension, r.cracks_shear,
        r.steps);
    s3.push_back(r.sigma3);
    s1.push_back(r.elastic.peak);
    out.tests.push_back(std::move(r));
  }
  // The session's tests are all finished (and journaled): its specimen is not needed again.
  if (log_) log_->drop_specimen("bonded" + session);
  out.mc = fit_mohr_coulomb(s3, s1);
  return out;
}

namespace {
std::string pct(double sim, double ref) { return fmt::format("{:+.1f} %", 100.0 * (sim - ref) / ref); }
}  // namespace

std::string specimen_description(const LabSetup& s, long particles) {
  const double r_mean = 0.5 * (s.spec.radius_min + s.spec.radius_max);
  return fmt::format(
      "Specimen {:.0f} x {:.0f} mm ({}), {} particles of radii {:.3g}-{:.3g} mm: height / mean radius = "
      "{:.0f} (the study's size rule asks L/R >= 125 for size-independent macro-properties; the "
      "study's 50 x 100 mm specimen has L/R ~ 150).",
      s.pack.size.x() * 1e3, s.pack.size.z() * 1e3, s.pack.shape == Container::Shape::kCylinder ? "cylinder" : "box",
      particles, s.spec.radius_min * 1e3, s.spec.radius_max * 1e3, s.pack.size.z() / r_mean);
}

std::string table1_markdown(const LabOutcome& o) {
  const StudyTable1& t = study_reference().table1;
  std::string t1 = "| quantity | lab | Pan et al. 2024 (PFC3D) | rockdem | rockdem vs lab |\n|---|---|---|---|---|\n";
  if (const LoadingResult* u = o.ucs()) {
    t1 += fmt::format("| E (GPa) | {:.2f} | {:.2f} | {:.2f} | {} |\n", t.e_gpa.lab, t.e_gpa.pfc3d,
                      u->elastic.e_tangent / 1e9, pct(u->elastic.e_tangent / 1e9, t.e_gpa.lab));
    t1 += fmt::format("| UCS (MPa) | {:.2f} | {:.2f} | {:.2f} | {} |\n", t.ucs_mpa.lab, t.ucs_mpa.pfc3d,
                      u->elastic.peak / 1e6, pct(u->elastic.peak / 1e6, t.ucs_mpa.lab));
    t1 += fmt::format("| Poisson ratio (bulk) | - | - | {:.3f} | - |\n", u->elastic.poisson);
    t1 += fmt::format("| Poisson ratio (surface gauge) | - | - | {:.3f} | - |\n", u->elastic.poisson_surface);
  }
  if (o.mc.valid)
    t1 += fmt::format(
        "| friction angle (deg) | {:.2f} | {:.2f} | {:.2f} | {} |\n| cohesion (MPa) | - | - | {:.2f} | - |\n",
        t.friction_angle_deg.lab, t.friction_angle_deg.pfc3d, o.mc.friction_angle_deg,
        pct(o.mc.friction_angle_deg, t.friction_angle_deg.lab), o.mc.cohesion / 1e6);
  return t1;
}

Json lab_summary(const LabOutcome& o, double seconds, int ranks) {
  Json tests = Json::array();
  for (const LoadingResult& r : o.tests)
    tests.push_back({{"sigma3_Pa", r.sigma3},
                     {"peak_Pa", r.elastic.peak},
                     {"peak_strain", r.elastic.peak_strain},
                     {"E_tangent50_Pa", r.elastic.e_tangent},
                     {"E_secant50_Pa", r.elastic.e_secant},
                     {"poisson", r.elastic.poisson},
                     {"poisson_surface", r.elastic.poisson_surface},
                     {"poisson_wall", r.sigma3 > 0.0 ? Json(r.elastic.poisson_wall) : Json(nullptr)},
                     {"gauge_bulk_balls", r.gauge_bulk_balls},
                     {"gauge_surface_balls", r.gauge_surface_balls},
                     {"platen_velocity_m_s", r.platen_velocity},
                     {"strain_rate_per_s", r.strain_rate},
                     {"platen_ramp_steps", r.ramp_steps},
                     {"platen_ramp_s", r.ramp_time},
                     {"platen_ramp_crossings", r.ramp_crossings},
                     {"p_wave_speed_estimate_m_s", r.p_wave_speed},
                     {"cracks_tension", r.cracks_tension},
                     {"cracks_shear", r.cracks_shear},
                     {"median_unbalanced_ratio", r.mean_ratio},
                     {"confinement_error", r.confinement_error},
                     {"confinement_error_peak", r.confinement_error_peak},
                     {"steps", r.steps},
                     {"peak_found", r.peak_found},
                     {"start_stress_Pa", r.start_stress},
                     {"unload_steps", r.unload_steps},
                     {"unload_converged", r.unload_converged},
                     {"unload_strain_axial", r.unload_strain_axial},
                     {"unload_strain_lateral", r.unload_strain_lateral},
                     {"broken_before_loading", r.broken_before_loading}});
  return {{"particles", o.particles},
          {"porosity", o.porosity},
          {"bonds", o.bonds},
          {"locked_in_stress_Pa", o.locked_in_stress},
          {"tests", tests},
          {"mohr_coulomb",
           {{"valid", o.mc.valid},
            {"cohesion_Pa", o.mc.cohesion},
            {"friction_angle_deg", o.mc.friction_angle_deg},
            {"r2", o.mc.r2}}},
          {"wall_seconds", seconds},
          {"ranks", ranks}};
}

}  // namespace rockdem

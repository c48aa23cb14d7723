// Scenario `compression`: the study's virtual lab (Pan et al. 2024, section 2.2):
// genesis of a bonded 50 x 100 mm cylinder (pack, then parallel bonds on the contacts),
// then a UCS test (sigma3 = 0) and triaxial tests at each test.confinements value, all
// from the same specimen; E, nu, UCS and, over confinements, the Mohr-Coulomb cohesion
// and friction angle, reported next to Table 1 of the study.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "io/csv.hpp"
#include "io/log.hpp"
#include "io/run_info.hpp"
#include "io/snapshot.hpp"
#include "parallel/timing_report.hpp"
#include "scenarios/compression_test.hpp"
#include "scenarios/material_config.hpp"
#include "scenarios/pack_stages.hpp"
#include "scenarios/scenario.hpp"
#include "scenarios/specimen_state.hpp"

namespace rockdem {

namespace {

// Table 1 of Pan et al. (2024): lab and the authors' PFC3D values at room temperature.
constexpr double kLabE = 26.64e9, kLabUcs = 58.72e6, kLabPhi = 51.14;
constexpr double kPaperE = 26.63e9, kPaperUcs = 59.69e6, kPaperPhi = 52.14;

struct TestSettings {
  std::vector<double> confinements{0.0};
  LoadingSettings loading;
  double pack_fric = 0.0;
  long relax_steps = 2000;
  double mass_scale = 1.0;
};

TestSettings read_test_settings(Config& cfg) {
  TestSettings t;
  t.confinements = cfg.get_double_list("test.confinements", {0.0}, Range::non_negative());
  if (t.confinements.empty()) throw ConfigError(fmt::format("{}: key 'test.confinements': give at least one value", cfg.source()));
  auto& l = t.loading;
  l.platen_velocity = cfg.get_double("test.platen_velocity", l.platen_velocity, Range::positive());
  l.post_peak_fraction = cfg.get_double("test.post_peak_fraction", l.post_peak_fraction, {0.0, 1.0, false, false});
  l.max_strain = cfg.get_double("test.max_strain", l.max_strain, Range::positive());
  l.record_every = cfg.get_int("test.record_every", l.record_every, {1.0, std::nullopt});
  l.max_steps = cfg.get_int("test.max_steps", l.max_steps, {1.0, std::nullopt});
  l.confine_tol = cfg.get_double("test.confine_tolerance", l.confine_tol, Range::positive());
  l.confine_steps_max = cfg.get_int("test.confine_steps_max", l.confine_steps_max, Range::non_negative());
  l.servo_alpha = cfg.get_double("test.servo_alpha", l.servo_alpha, {0.0, 1.0, false, true});
  l.servo_vmax = cfg.get_double("test.servo_vmax", l.servo_vmax, Range::positive());
  l.ratio_warn = cfg.get_double("test.ratio_warn", l.ratio_warn, Range::positive());
  l.progress_seconds = cfg.get_double("output.progress_seconds", l.progress_seconds, Range::positive());
  t.pack_fric = cfg.get_double("pack.fric", 0.0, Range::non_negative());
  t.relax_steps = cfg.get_int("test.relax_steps", t.relax_steps, Range::non_negative());
  t.mass_scale = cfg.get_double("test.mass_scale", 1.0, {1.0, std::nullopt});
  return t;
}

std::string pct(double sim, double ref) { return fmt::format("{:+.1f} %", 100.0 * (sim - ref) / ref); }

}  // namespace

int run_compression(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const ParticleSpec spec = read_particle_spec(cfg);
  EngineSettings es = read_engine_settings(cfg);
  PackSettings ps = read_pack_settings(cfg);
  const BondParams bp = read_bond_params(cfg, ctx.seed);
  TestSettings ts = read_test_settings(cfg);
  cfg.check_unknown();
  write_run_info(ctx.comm, ctx.out, cfg, "compression", ctx.seed, ctx.command_line);

  // --- genesis: frictionless packing, then bonds with the material friction ---
  const double material_fric = es.contact.fric;
  es.contact.fric = ts.pack_fric;
  es.radius_hint = spec.radius_max;
  es.bond_law.mcf = bp.effective_mcf();
  es.bond_law.tan_phi = bp.tan_phi();
  Engine e(ctx.comm, es);
  Container box(e, ps.shape, ps.size, ps.wall_fric);
  e.settings().domain = box.bounding_box(2.0 * spec.radius_max);
  const double scale0 = box.generate(e, spec, ps.porosity, ctx.seed);
  e.initialize();
  PackRecorder rec(ctx, e, box);
  SnapshotSeries snaps((ctx.out / "snapshots").string(), "particles");
  run_pack_stages(e, box, spec, ps, scale0, ctx.seed, rec, snaps);
  e.settings().contact.fric = material_fric;
  if (ts.mass_scale > 1.0) {
    // Quasi-static density scaling (physics.md §11.3): heavier inertia, larger stable dt.
    auto& p = e.particles();
    for (std::size_t i = 0; i < p.n_owned; ++i) {
      p.m[i] *= ts.mass_scale;
      p.inertia[i] *= ts.mass_scale;
    }
    e.request_rebuild();
    e.step();
  }
  const long nbonds = e.install_bonds(bp);
  e.request_rebuild();
  e.run(ts.relax_steps);
  const GlobalStats g0 = e.stats();
  const ContainerState cs0 = box.measure(e, g0.ball_volume);
  log::info("specimen: {} particles, porosity {:.4f}, {} bonds installed ({:.2f} per particle), dt {:.3e} s",
            g0.particles, cs0.porosity, nbonds, 2.0 * nbonds / g0.particles, e.dt());
  snaps.write(ctx.comm, e.particles(), e.step_index(), e.time());
  const SpecimenState specimen = SpecimenState::save(e);

  // --- the tests ---
  CsvWriter curve((ctx.out / "curves.csv").string(), curve_columns(), ctx.comm.root());
  CsvWriter cracks((ctx.out / "cracks.csv").string(), crack_columns(), ctx.comm.root());
  std::vector<LoadingResult> results;
  std::vector<double> s3, s1;
  for (std::size_t t = 0; t < ts.confinements.size(); ++t) {
    if (t > 0) specimen.load(e);
    LoadingResult r = run_loading_test(e, box, ts.confinements[t], spec.radius_max, ts.loading, static_cast<int>(t),
                                       curve, cracks);
    log::info("test {}: sigma3 = {:.3g} MPa: peak {:.4g} MPa at strain {:.4g}, E_t50 {:.4g} GPa, E_s50 {:.4g} GPa, "
              "nu {:.3f}, cracks {} tension + {} shear, {} steps",
              t, r.sigma3 / 1e6, r.elastic.peak / 1e6, r.elastic.peak_strain, r.elastic.e_tangent / 1e9,
              r.elastic.e_secant / 1e9, r.elastic.poisson, r.cracks_tension, r.cracks_shear, r.steps);
    s3.push_back(r.sigma3);
    s1.push_back(r.elastic.peak);
    results.push_back(std::move(r));
  }
  const MohrCoulombFit mc = fit_mohr_coulomb(s3, s1);
  const std::string table = timing_report(e, rec.elapsed(), e.step_index());

  if (ctx.comm.root()) {
    log::info("{}", table);
    write_text_atomic(ctx.out / "timing.txt", table);
    const LoadingResult* ucs = nullptr;
    for (const auto& r : results)
      if (r.sigma3 == 0.0) ucs = &r;
    std::string tests;
    for (const auto& r : results)
      tests += fmt::format("{}    {{\"sigma3_Pa\": {:.6g}, \"peak_Pa\": {:.6g}, \"peak_strain\": {:.6g}, "
                           "\"E_tangent50_Pa\": {:.6g}, \"E_secant50_Pa\": {:.6g}, \"poisson\": {:.4f}, "
                           "\"cracks_tension\": {}, \"cracks_shear\": {}, \"median_unbalanced_ratio\": {:.4g}, "
                           "\"confinement_error\": {:.4g}, \"steps\": {}}}",
                           tests.empty() ? "" : ",\n", r.sigma3, r.elastic.peak, r.elastic.peak_strain,
                           r.elastic.e_tangent, r.elastic.e_secant, r.elastic.poisson, r.cracks_tension,
                           r.cracks_shear, r.mean_ratio, r.confinement_error, r.steps);
    write_text_atomic(
        ctx.out / "summary.json",
        fmt::format("{{\n  \"particles\": {},\n  \"porosity\": {:.6f},\n  \"bonds\": {},\n  \"tests\": [\n{}\n  ],\n"
                    "  \"mohr_coulomb\": {{\"valid\": {}, \"cohesion_Pa\": {:.6g}, \"friction_angle_deg\": {:.4f}, "
                    "\"r2\": {:.5f}}},\n  \"wall_seconds\": {:.4g},\n  \"ranks\": {}\n}}\n",
                    g0.particles, cs0.porosity, nbonds, tests, mc.valid ? "true" : "false", mc.cohesion,
                    mc.friction_angle_deg, mc.r2, rec.elapsed(), ctx.comm.size));
    // The study's Table 1 layout: quantity | lab | Pan et al. PFC3D | rockdem | error vs lab.
    std::string t1 = "| quantity | lab | Pan et al. 2024 (PFC3D) | rockdem | rockdem vs lab |\n|---|---|---|---|---|\n";
    if (ucs) {
      t1 += fmt::format("| E (GPa) | {:.2f} | {:.2f} | {:.2f} | {} |\n", kLabE / 1e9, kPaperE / 1e9,
                        ucs->elastic.e_tangent / 1e9, pct(ucs->elastic.e_tangent, kLabE));
      t1 += fmt::format("| UCS (MPa) | {:.2f} | {:.2f} | {:.2f} | {} |\n", kLabUcs / 1e6, kPaperUcs / 1e6,
                        ucs->elastic.peak / 1e6, pct(ucs->elastic.peak, kLabUcs));
      t1 += fmt::format("| Poisson ratio | - | - | {:.3f} | - |\n", ucs->elastic.poisson);
    }
    if (mc.valid)
      t1 += fmt::format("| friction angle (deg) | {:.2f} | {:.2f} | {:.2f} | {} |\n| cohesion (MPa) | - | - | {:.2f} | - |\n",
                        kLabPhi, kPaperPhi, mc.friction_angle_deg, pct(mc.friction_angle_deg, kLabPhi), mc.cohesion / 1e6);
    write_text_atomic(ctx.out / "table1.md", t1);
    log::info("\n{}", t1);
    // Plot if matplotlib is there (tools/plot_compression.py); results do not depend on it.
    // Debian's interpreter, where python3-matplotlib installs (a PATH python may lack it).
    const std::string cmd = fmt::format("/usr/bin/python3 \"{}/tools/plot_compression.py\" \"{}\" > /dev/null 2>&1",
                                        ROCKDEM_SOURCE_DIR, ctx.out.string());
    if (std::system(cmd.c_str()) == 0) log::info("plot: {}", (ctx.out / "stress_strain.png").string());
  }
  log::info("results in {}", ctx.out.string());
  return 0;
}

}  // namespace rockdem

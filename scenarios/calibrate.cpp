// `rockdem calibrate FILE.toml`: find micro-parameters that reproduce macro targets
// (physics.md §14, the PFC calibration sequence), automatically:
//   E    <- moduli E* = E_b* scaled by E_target / E_measured   (E is proportional to them)
//   nu   <- stiffness ratios kn/ks scaled by nu_target / nu_measured (nu grows with it)
//   UCS  <- bond strengths sigma_c and c scaled together by UCS_target / UCS_measured
//   phi  <- bond friction angle moved by (phi_target - phi_measured)
// iterated until every target is within calibrate.tolerance (default 5 %, the study's
// bar) or calibrate.max_iterations. The packing is made once (it does not depend on these
// parameters: genesis is frictionless and unbonded); each iteration bonds it afresh.
// Writes calibration.csv (every iteration), calibration.md (the final table in the layout
// of the study's Table 1) and calibrated.toml (a `compression` scenario with the result).
#include <cmath>

#include <fmt/format.h>

#include "io/log.hpp"
#include "io/run_info.hpp"
#include "scenarios/lab.hpp"

namespace rockdem {

namespace {

struct Targets {
  double e = 26.64e9, ucs = 58.72e6, phi = 51.14;  // Pan et al. (2024), Table 1 (lab)
  double nu = 0.0;                                 // 0: not a target
  double tol = 0.05;
  int max_iterations = 8;
};

Targets read_targets(Config& cfg) {
  Targets t;
  t.e = cfg.get_double("calibrate.E", t.e, Range::positive());
  t.ucs = cfg.get_double("calibrate.UCS", t.ucs, Range::positive());
  t.phi = cfg.get_double("calibrate.friction_angle", t.phi, {0.0, 90.0, false, false});
  t.nu = cfg.get_double("calibrate.poisson", 0.0, {0.0, 0.5, true, false});
  t.tol = cfg.get_double("calibrate.tolerance", t.tol, Range::positive());
  t.max_iterations = static_cast<int>(cfg.get_int("calibrate.max_iterations", t.max_iterations, {1.0, 100.0}));
  return t;
}

struct Measured {
  double e = 0, ucs = 0, phi = 0, nu = 0;
};

Measured measure(const LabOutcome& o) {
  Measured m;
  if (const LoadingResult* u = o.ucs()) {
    m.e = u->elastic.e_tangent;
    m.ucs = u->elastic.peak;
    m.nu = u->elastic.poisson;
  }
  if (o.mc.valid) m.phi = o.mc.friction_angle_deg;
  return m;
}

double rel(double v, double t) { return t != 0.0 ? (v - t) / t : 0.0; }

}  // namespace

int run_calibrate(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const LabSetup setup = read_lab_setup(cfg, ctx.seed);
  const Targets tg = read_targets(cfg);
  cfg.check_unknown();
  if (setup.confinements.size() < 2 || setup.confinements.front() != 0.0)
    throw ConfigError(fmt::format("{}: key 'test.confinements': calibration needs 0 (UCS) first and at least one "
                                  "confinement > 0 (friction angle)", cfg.source()));
  write_run_info(ctx.comm, ctx.out, cfg, "calibrate", ctx.seed, ctx.command_line);
  Lab lab(ctx, setup);
  CsvWriter curves((ctx.out / "curves.csv").string(), curve_columns(), ctx.comm.root());
  CsvWriter cracks((ctx.out / "cracks.csv").string(), crack_columns(), ctx.comm.root());
  CsvWriter iters((ctx.out / "calibration.csv").string(),
                  {"iteration", "emod", "bond_emod", "kratio", "bond_kratio", "tensile_strength", "cohesion",
                   "friction_angle", "E", "UCS", "phi", "nu", "err_E", "err_UCS", "err_phi", "err_nu"},
                  ctx.comm.root());
  MicroParams m = setup.micro;
  LabOutcome best;
  bool converged = false;
  int it = 0;
  for (; it < tg.max_iterations; ++it) {
    const LabOutcome o = lab.run(m, curves, cracks, static_cast<int>(it * setup.confinements.size()));
    const Measured x = measure(o);
    const double eE = rel(x.e, tg.e), eU = rel(x.ucs, tg.ucs), eP = rel(x.phi, tg.phi);
    const double eN = tg.nu > 0 ? rel(x.nu, tg.nu) : 0.0;
    iters.row({static_cast<double>(it), m.emod, m.bond.emod, m.kratio, m.bond.kratio, m.bond.ten, m.bond.coh,
               m.bond.fa_deg, x.e, x.ucs, x.phi, x.nu, eE, eU, eP, eN});
    log::info("calibrate iteration {}: E {:.4g} GPa ({:+.1f} %), UCS {:.4g} MPa ({:+.1f} %), phi {:.2f} deg ({:+.1f} %), "
              "nu {:.3f}", it, x.e / 1e9, 100 * eE, x.ucs / 1e6, 100 * eU, x.phi, 100 * eP, x.nu);
    best = o;
    if (std::abs(eE) < tg.tol && std::abs(eU) < tg.tol && std::abs(eP) < tg.tol && std::abs(eN) < tg.tol) {
      converged = true;
      break;
    }
    if (x.e <= 0 || x.ucs <= 0 || x.phi <= 0) {
      log::warn("calibrate: a measurement failed (E, UCS or phi not positive); stopping");
      break;
    }
    // The PFC sequence, all at once: each macro property is driven by one micro parameter.
    const double fe = tg.e / x.e;
    m.emod *= fe;
    m.bond.emod *= fe;
    if (tg.nu > 0 && x.nu > 0) {
      const double fn = std::clamp(tg.nu / x.nu, 0.5, 2.0);
      m.kratio = std::clamp(m.kratio * fn, 1.0, 6.0);
      m.bond.kratio = std::clamp(m.bond.kratio * fn, 1.0, 6.0);
    }
    const double fu = tg.ucs / x.ucs;
    m.bond.ten *= fu;
    m.bond.coh *= fu;
    m.bond.fa_deg = std::clamp(m.bond.fa_deg + (tg.phi - x.phi), 1.0, 89.0);
  }
  if (ctx.comm.root()) {
    const Measured x = measure(best);
    std::string md = fmt::format("Calibration {} after {} iteration(s) (tolerance {:.1f} %), {} particles, {} ranks, {:.0f} s.\n\n",
                                 converged ? "converged" : "did NOT converge", it + (converged ? 1 : 0), 100 * tg.tol,
                                 best.particles, ctx.comm.size, lab.elapsed());
    md += "| quantity | target | rockdem | error |\n|---|---|---|---|\n";
    md += fmt::format("| E (GPa) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.e / 1e9, x.e / 1e9, 100 * rel(x.e, tg.e));
    md += fmt::format("| UCS (MPa) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.ucs / 1e6, x.ucs / 1e6, 100 * rel(x.ucs, tg.ucs));
    md += fmt::format("| friction angle (deg) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.phi, x.phi, 100 * rel(x.phi, tg.phi));
    if (tg.nu > 0) md += fmt::format("| Poisson ratio | {:.3f} | {:.3f} | {:+.1f} % |\n", tg.nu, x.nu, 100 * rel(x.nu, tg.nu));
    md += "\nIn the layout of the study's Table 1:\n\n" + table1_markdown(best);
    md += fmt::format("\nMicro-parameters found: E* = {:.4g} Pa, E_b* = {:.4g} Pa, kn/ks = {:.3g}, kn_b/ks_b = {:.3g}, "
                      "sigma_c = {:.4g} Pa, c = {:.4g} Pa, phi_b = {:.3g} deg (mu = {:.3g}, theta_b = {:.3g}).\n",
                      m.emod, m.bond.emod, m.kratio, m.bond.kratio, m.bond.ten, m.bond.coh, m.bond.fa_deg, m.fric,
                      m.bond.theta);
    write_text_atomic(ctx.out / "calibration.md", md);
    log::info("\n{}", md);
    // A ready-to-run scenario with the parameters of the last iteration.
    Config out = cfg;
    out.set("run.scenario=\"compression\"");
    out.set(fmt::format("contact.emod={:.6g}", m.emod));
    out.set(fmt::format("contact.kratio={:.6g}", m.kratio));
    out.set(fmt::format("bond.emod={:.6g}", m.bond.emod));
    out.set(fmt::format("bond.kratio={:.6g}", m.bond.kratio));
    out.set(fmt::format("bond.tensile_strength={:.6g}", m.bond.ten));
    out.set(fmt::format("bond.cohesion={:.6g}", m.bond.coh));
    out.set(fmt::format("bond.friction_angle={:.6g}", m.bond.fa_deg));
    write_text_atomic(ctx.out / "calibrated.toml",
                      fmt::format("# written by rockdem calibrate from {}\n{}\n", cfg.source(), out.text()));
    write_text_atomic(ctx.out / "summary.json", lab_summary_json(best, lab.elapsed(), ctx.comm.size));
    plot_compression(ctx.out);
  }
  return converged ? 0 : 3;
}

}  // namespace rockdem

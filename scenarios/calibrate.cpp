// `rockdem calibrate FILE.toml`: find micro-parameters that reproduce macro targets
// (physics.md §14, the PFC calibration sequence), automatically:
//   E    <- moduli E* = E_b* scaled by E_target / E_measured   (E is proportional to them)
//   nu   <- stiffness ratios kn/ks scaled by nu_target / nu_measured (nu grows with it)
//   UCS  <- bond strengths sigma_c and c scaled together by UCS_target / UCS_measured
//   phi  <- one lever (calibrate.phi_lever): the bonded fraction theta_b (default), the
//           bond cohesion ratio c / sigma_c, the bond friction angle or the ball friction,
//           moved by a secant step on the last two iterations (a preset first step)
// iterated until every target is within calibrate.tolerance (default 5 %, the study's
// bar) or calibrate.max_iterations. Each outer iteration: UCS-only tries (at most
// calibrate.ucs_tries) until E, UCS (and nu if a target) are within half the tolerance,
// then the triaxials. The packing is made once for a modulus and again when E* moves far
// (Lab::bond); each try bonds it afresh.
//
// Why the bonded fraction for phi: measured on the 10 x 20 mm specimen (E* = 40 GPa,
// sigma_c = 120 MPa, confinements 0 / 5 / 10 MPa), phi_b 75 -> 83 deg moved phi only
// 43.4 -> 44.8 deg and cut UCS by 21 % (c - sigma tan(phi_b) falls in tension), c/sigma_c
// 2 -> 4 and mu 0.97 -> 2 moved it by < 1.5 deg, theta_b 0.7 -> 0.5 by +2.7 deg; on 20 x 40
// mm theta_b 0.7 -> 0.53 gave 48.7 -> 51.0 deg.
// Writes calibration.csv (every iteration), calibration.md (the final table in the layout
// of the study's Table 1) and calibrated.toml (a `compression` scenario with the result).
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "io/checkpoint/checkpointer.hpp"
#include "io/log.hpp"
#include "io/run_info.hpp"
#include "scenarios/blocks/lab.hpp"
#include "scenarios/blocks/stage_log.hpp"
#include "scenarios/blocks/study_reference.hpp"

namespace rockdem {

namespace {

enum class PhiLever { kCohesionRatio, kBondFrictionAngle, kFriction, kBondedFraction };

struct Targets {
  double e = 0, ucs = 0, phi = 0;  // default: the study's Table 1 (lab), data/pan2024_reference.toml
  double nu = 0.0;                 // 0: not a target
  double tol = 0.05;
  int max_iterations = 8;
  PhiLever lever = PhiLever::kBondedFraction;
  int inner_max = 3;  // UCS-only tries per outer iteration
};

Targets read_targets(Config& cfg) {
  Targets t;
  // The study's lab values (Table 1) are read only for a target left to its default.
  const auto or_table1 = [&](std::string_view key, auto value) {
    return cfg.has(key) ? 0.0 : value(study_reference().table1);
  };
  t.e = cfg.get_double("calibrate.E", or_table1("calibrate.E", [](auto& r) { return r.e_gpa.lab * 1e9; }),
                       Range::positive());
  t.ucs = cfg.get_double("calibrate.UCS", or_table1("calibrate.UCS", [](auto& r) { return r.ucs_mpa.lab * 1e6; }),
                         Range::positive());
  t.phi = cfg.get_double("calibrate.friction_angle",
                         or_table1("calibrate.friction_angle", [](auto& r) { return r.friction_angle_deg.lab; }),
                         {0.0, 90.0, false, false});
  t.nu = cfg.get_double("calibrate.poisson", 0.0, {0.0, 0.5, true, false});
  t.tol = cfg.get_double("calibrate.tolerance", t.tol, Range::positive());
  t.max_iterations = static_cast<int>(cfg.get_int("calibrate.max_iterations", t.max_iterations, {1.0, 100.0}));
  t.inner_max = static_cast<int>(cfg.get_int("calibrate.ucs_tries", t.inner_max, {1.0, 20.0}));
  const std::string lever = cfg.get_choice("calibrate.phi_lever", "bonded_fraction",
                                           {"cohesion_ratio", "bond_friction_angle", "friction", "bonded_fraction"});
  t.lever = lever == "cohesion_ratio"    ? PhiLever::kCohesionRatio
            : lever == "friction"        ? PhiLever::kFriction
            : lever == "bonded_fraction" ? PhiLever::kBondedFraction
                                         : PhiLever::kBondFrictionAngle;
  return t;
}

struct LeverSpec {
  PhiLever kind;
  const char* name;
  double lo, hi;        // allowed range of the lever
  double first_factor;  // first step: lever * or / this (angle: + or - the error in degrees)
  double sign;          // +1: phi rises with the lever, -1: falls (bonded fraction)
};

LeverSpec lever_spec(PhiLever k) {
  switch (k) {
    case PhiLever::kCohesionRatio: return {k, "cohesion_ratio", 0.5, 20.0, 1.5, 1.0};
    case PhiLever::kBondFrictionAngle: return {k, "bond_friction_angle", 1.0, 89.0, 1.0, 1.0};
    case PhiLever::kFriction: return {k, "friction", 0.05, 5.0, 1.5, 1.0};
    case PhiLever::kBondedFraction: return {k, "bonded_fraction", 0.2, 1.0, 1.15, -1.0};
  }
  return {k, "?", 0, 0, 1, 1};
}

double lever_value(const MicroParams& m, PhiLever k) {
  switch (k) {
    case PhiLever::kCohesionRatio: return m.bond.coh / m.bond.ten;
    case PhiLever::kBondFrictionAngle: return m.bond.fa_deg;
    case PhiLever::kFriction: return m.fric;
    case PhiLever::kBondedFraction: return m.bond.theta;
  }
  return 0;
}

void set_lever(MicroParams& m, PhiLever k, double v) {
  switch (k) {
    case PhiLever::kCohesionRatio: m.bond.coh = v * m.bond.ten; break;
    case PhiLever::kBondFrictionAngle: m.bond.fa_deg = v; break;
    case PhiLever::kFriction: m.fric = v; break;
    case PhiLever::kBondedFraction: m.bond.theta = v; break;
  }
}

// The next lever value for the friction angle: secant through the last two (lever, phi)
// points when they are informative (phi moved by more than 0.3 deg, in the expected
// direction given by the lever's sign), else the preset step. Steps are limited to a
// factor 2 (or 10 deg) so that one noisy measurement cannot throw the search away.
double next_lever(const LeverSpec& ls, double v, double phi, double target, double v_prev, double phi_prev) {
  const bool angle = ls.kind == PhiLever::kBondFrictionAngle;
  double nv;
  const double dv = v - v_prev, dphi = phi - phi_prev;
  if (v_prev > 0 && std::abs(dv) > 1e-12 && std::abs(dphi) > 0.3 && ls.sign * dphi / dv > 0) {
    nv = v + (target - phi) * dv / dphi;
  } else if (angle) {
    nv = v + (target - phi);
  } else {
    nv = (target > phi) == (ls.sign > 0) ? v * ls.first_factor : v / ls.first_factor;
  }
  nv = angle ? std::clamp(nv, v - 10.0, v + 10.0) : std::clamp(nv, 0.5 * v, 2.0 * v);
  return std::clamp(nv, ls.lo, ls.hi);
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
  if (tg.lever == PhiLever::kBondedFraction && setup.micro.bond.mode != ThetaMode::kBondedFraction)
    throw ConfigError(
        fmt::format("{}: key 'calibrate.phi_lever' = \"bonded_fraction\": needs bond.theta_b_mode = "
                    "\"bonded_fraction\"",
                    cfg.source()));
  if (setup.confinements.size() < 2 || setup.confinements.front() != 0.0)
    throw ConfigError(
        fmt::format("{}: key 'test.confinements': calibration needs 0 (UCS) first and at least one "
                    "confinement > 0 (friction angle)",
                    cfg.source()));
  StageLog stages(ctx, "calibrate", read_checkpoint_settings(cfg, ctx.out));
  const ScenarioRun run(ctx, "calibrate");
  const auto t_start = std::chrono::steady_clock::now();
  Lab lab(ctx, setup, &stages);
  CsvWriter& curves = stages.csv("curves.csv", curve_columns());
  CsvWriter& cracks = stages.csv("cracks.csv", crack_columns());
  // A restart replays the search from the journal's test results, which writes every row of
  // calibration.csv again: the file starts afresh.
  CsvWriter iters((ctx.out / "calibration.csv").string(),
                  {"iteration", "stage", "emod", "bond_emod", "kratio", "bond_kratio", "tensile_strength", "cohesion",
                   "friction_angle", "fric", "theta_b", "E", "UCS", "phi", "nu", "err_E", "err_UCS", "err_phi",
                   "err_nu"},
                  ctx.comm.root());
  std::vector<double> triaxial(setup.confinements.begin() + 1, setup.confinements.end());
  MicroParams m = setup.micro;
  MicroParams best_m = m;  // the parameters of the iteration with the smallest worst error
  LabOutcome best;
  double best_err = 1e300;
  double lever_prev = -1, phi_prev = 0;  // the previous outer iteration's phi lever and phi
  const LeverSpec ls = lever_spec(tg.lever);
  bool converged = false;
  bool failed = false;  // a UCS test gave no E or UCS
  int it = 0, test_no = 0, row = 0;
  auto log_row = [&](int stage, const Measured& x) {
    iters.row({static_cast<double>(row++), static_cast<double>(stage), m.emod, m.bond.emod, m.kratio, m.bond.kratio,
               m.bond.ten, m.bond.coh, m.bond.fa_deg, m.fric, m.bond.theta, x.e, x.ucs, x.phi, x.nu, rel(x.e, tg.e),
               rel(x.ucs, tg.ucs), x.phi > 0 ? rel(x.phi, tg.phi) : 0.0, tg.nu > 0 ? rel(x.nu, tg.nu) : 0.0});
  };
  int completed = 0;           // outer iterations with a phi measurement
  int geneses_prev = 0;        // Lab::geneses() at the previous outer iteration
  double best_packed_for = 0;  // the modulus the best iteration's packing was made for
  for (; it < tg.max_iterations; ++it) {
    // 1. E and UCS at the current lever, from UCS tests alone: on a fixed packing E is
    //    linear in the moduli and UCS in the strengths, so proportional steps converge in
    //    one or two tries (the PFC sequence; cheap: no triaxial).
    LabOutcome u;
    Measured x;
    for (int inner = 0;; ++inner) {
      u = lab.run(m, curves, cracks, test_no, {}, {0.0}, fmt::format("_{}", test_no));
      ++test_no;
      x = measure(u);
      log_row(1, x);
      log::info("calibrate {}.{}: E {:.4g} GPa ({:+.1f} %), UCS {:.4g} MPa ({:+.1f} %), nu {:.3f}", it, inner,
                x.e / 1e9, 100 * rel(x.e, tg.e), x.ucs / 1e6, 100 * rel(x.ucs, tg.ucs), x.nu);
      if (x.e <= 0 || x.ucs <= 0) {
        log::warn("calibrate: the UCS test gave no E or UCS; stopping");
        failed = true;
        break;
      }
      const bool e_ok = std::abs(rel(x.e, tg.e)) < 0.5 * tg.tol, u_ok = std::abs(rel(x.ucs, tg.ucs)) < 0.5 * tg.tol;
      const bool n_ok = tg.nu <= 0 || std::abs(rel(x.nu, tg.nu)) < 0.5 * tg.tol;
      if ((e_ok && u_ok && n_ok) || inner + 1 >= tg.inner_max) break;
      const double fe = tg.e / x.e, fu = tg.ucs / x.ucs;
      m.emod *= fe;
      m.bond.emod *= fe;
      m.bond.ten *= fu;
      m.bond.coh *= fu;
      if (tg.nu > 0 && x.nu > 0) {
        const double fn = std::clamp(tg.nu / x.nu, 0.5, 2.0);
        m.kratio = std::clamp(m.kratio * fn, 1.0, 6.0);
        m.bond.kratio = std::clamp(m.bond.kratio * fn, 1.0, 6.0);
      }
    }
    if (failed) break;  // (the loop's only exit for it)
    // 2. The triaxial tests with the same parameters (the same bonded specimen) -> phi.
    LabOutcome t = lab.run(m, curves, cracks, test_no, {}, triaxial, fmt::format("_{}", test_no));
    test_no += static_cast<int>(triaxial.size());
    LabOutcome o = u;
    std::vector<double> s3, s1;
    for (auto& r : t.tests) o.tests.push_back(r);
    for (const auto& r : o.tests) {
      s3.push_back(r.sigma3);
      s1.push_back(r.elastic.peak);
    }
    o.mc = fit_mohr_coulomb(s3, s1);
    x = measure(o);
    log_row(2, x);
    ++completed;
    const double eE = rel(x.e, tg.e), eU = rel(x.ucs, tg.ucs), eP = rel(x.phi, tg.phi);
    const double eN = tg.nu > 0 ? rel(x.nu, tg.nu) : 0.0;
    log::info(
        "calibrate iteration {}: E {:.4g} GPa ({:+.1f} %), UCS {:.4g} MPa ({:+.1f} %), phi {:.2f} deg ({:+.1f} %), "
        "nu {:.3f}, {} = {:.4g}",
        it, x.e / 1e9, 100 * eE, x.ucs / 1e6, 100 * eU, x.phi, 100 * eP, x.nu, ls.name, lever_value(m, tg.lever));
    const double worst = std::max({std::abs(eE), std::abs(eU), std::abs(eP), std::abs(eN)});
    if (worst < best_err) {
      best_err = worst;
      best = o;
      best_m = m;
      best_packed_for = lab.packed_for_emod();
    }
    if (worst < tg.tol) {
      converged = true;
      break;
    }
    if (x.phi <= 0) {
      log::warn("calibrate: the Mohr-Coulomb fit failed; stopping");
      break;
    }
    // 3. The friction-angle lever, by a secant step between outer iterations (each of them
    //    has E and UCS near the targets, so they are comparable materials).
    // A new genesis since the last point is another specimen: no secant across it.
    const double v = lever_value(m, tg.lever);
    const bool same_specimen = lab.geneses() == geneses_prev;
    geneses_prev = lab.geneses();
    const double nv = next_lever(ls, v, x.phi, tg.phi, same_specimen ? lever_prev : -1.0, phi_prev);
    lever_prev = v;
    phi_prev = x.phi;
    set_lever(m, tg.lever, nv);
  }
  m = best_m;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  run.write_timing(lab.engine(), lab.engine().step_index());
  if (ctx.comm.root()) {
    const Measured x = measure(best);
    std::string md = fmt::format(
        "Calibration {} after {} iteration(s) (tolerance {:.1f} %), {} particles, {} ranks, {:.0f} s.\n\n",
        converged ? "converged" : "did NOT converge", completed, 100 * tg.tol, best.particles, ctx.comm.size, seconds);
    md += "| quantity | target | rockdem | error |\n|---|---|---|---|\n";
    md += fmt::format("| E (GPa) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.e / 1e9, x.e / 1e9, 100 * rel(x.e, tg.e));
    md += fmt::format("| UCS (MPa) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.ucs / 1e6, x.ucs / 1e6,
                      100 * rel(x.ucs, tg.ucs));
    md += fmt::format("| friction angle (deg) | {:.2f} | {:.2f} | {:+.1f} % |\n", tg.phi, x.phi,
                      100 * rel(x.phi, tg.phi));
    if (tg.nu > 0)
      md += fmt::format("| Poisson ratio | {:.3f} | {:.3f} | {:+.1f} % |\n", tg.nu, x.nu, 100 * rel(x.nu, tg.nu));
    md += "\nIn the layout of the study's Table 1:\n\n" + table1_markdown(best);
    md += fmt::format(
        "\nMicro-parameters found: E* = {:.4g} Pa, E_b* = {:.4g} Pa, kn/ks = {:.3g}, kn_b/ks_b = {:.3g}, "
        "sigma_c = {:.4g} Pa, c = {:.4g} Pa, phi_b = {:.3g} deg (mu = {:.3g}, theta_b = {:.3g}).\n",
        m.emod, m.bond.emod, m.kratio, m.bond.kratio, m.bond.ten, m.bond.coh, m.bond.fa_deg, m.fric, m.bond.theta);
    run.write_text("calibration.md", md);
    log::info("\n{}", md);
    // A ready-to-run scenario with the parameters of the best iteration.
    Config out = cfg;
    out.set("run.scenario=\"compression\"");
    out.erase("calibrate");  // the targets are not keys of a compression run
    // How this search was checkpointed (and where it was told to stop) is not the material.
    out.erase("checkpoint");
    // The same specimen as the best iteration: its genesis geometry was made for this E*.
    out.set(fmt::format("pack.genesis_for_emod={:.6g}", best_packed_for));
    out.set(fmt::format("run.output=\"{}\"", (ctx.out / "compression").string()));
    out.set(fmt::format("contact.emod={:.6g}", m.emod));
    out.set(fmt::format("contact.kratio={:.6g}", m.kratio));
    out.set(fmt::format("bond.emod={:.6g}", m.bond.emod));
    out.set(fmt::format("bond.kratio={:.6g}", m.bond.kratio));
    out.set(fmt::format("bond.tensile_strength={:.6g}", m.bond.ten));
    out.set(fmt::format("bond.cohesion={:.6g}", m.bond.coh));
    out.set(fmt::format("bond.friction_angle={:.6g}", m.bond.fa_deg));
    out.set(fmt::format("bond.theta_b={:.6g}", m.bond.theta));
    out.set(fmt::format("contact.fric={:.6g}", m.fric));
    run.write_text("calibrated.toml",
                   fmt::format("# written by rockdem calibrate from {}\n{}\n", cfg.source(), out.text()));
    run.write_json("summary.json", lab_summary(best, seconds, ctx.comm.size));
    run.plot("plot_compression.py", "stress_strain.png");
  }
  return run.finish(converged ? 0 : 3);
}

}  // namespace rockdem

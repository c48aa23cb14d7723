// Scenario `compression`: the study's virtual lab (Pan et al. 2024, section 2.2):
// genesis of a bonded 50 x 100 mm cylinder (pack, then parallel bonds on the contacts),
// then a UCS test (sigma3 = 0) and triaxial tests at each test.confinements value, all
// from the same specimen; E, nu, UCS and, over confinements, the Mohr-Coulomb cohesion
// and friction angle, reported next to Table 1 of the study.
#include <cstdlib>

#include <fmt/format.h>

#include "io/log.hpp"
#include "io/run_info.hpp"
#include "parallel/timing_report.hpp"
#include "scenarios/blocks/lab.hpp"

namespace rockdem {

std::string lab_summary_json(const LabOutcome& o, double seconds, int ranks) {
  std::string tests;
  for (const auto& r : o.tests)
    tests += fmt::format("{}    {{\"sigma3_Pa\": {:.6g}, \"peak_Pa\": {:.6g}, \"peak_strain\": {:.6g}, "
                         "\"E_tangent50_Pa\": {:.6g}, \"E_secant50_Pa\": {:.6g}, \"poisson\": {:.4f}, "
                         "\"cracks_tension\": {}, \"cracks_shear\": {}, \"median_unbalanced_ratio\": {:.4g}, "
                         "\"confinement_error\": {:.4g}, \"confinement_error_peak\": {:.4g}, \"steps\": {}, "
                         "\"peak_found\": {}, \"start_stress_Pa\": {:.6g}, \"unload_steps\": {}, \"unload_converged\": {}, "
                         "\"unload_strain_axial\": {:.6g}, \"unload_strain_lateral\": {:.6g}, "
                         "\"broken_before_loading\": {}}}",
                         tests.empty() ? "" : ",\n", r.sigma3, r.elastic.peak, r.elastic.peak_strain,
                         r.elastic.e_tangent, r.elastic.e_secant, r.elastic.poisson, r.cracks_tension,
                         r.cracks_shear, r.mean_ratio, r.confinement_error, r.confinement_error_peak, r.steps,
                         r.peak_found ? "true" : "false", r.start_stress, r.unload_steps,
                         r.unload_converged ? "true" : "false", r.unload_strain_axial, r.unload_strain_lateral,
                         r.broken_before_loading);
  return fmt::format("{{\n  \"particles\": {},\n  \"porosity\": {:.6f},\n  \"bonds\": {},\n  \"locked_in_stress_Pa\": {:.6g},\n  \"tests\": [\n{}\n  ],\n"
                     "  \"mohr_coulomb\": {{\"valid\": {}, \"cohesion_Pa\": {:.6g}, \"friction_angle_deg\": {:.4f}, "
                     "\"r2\": {:.5f}}},\n  \"wall_seconds\": {:.4g},\n  \"ranks\": {}\n}}\n",
                     o.particles, o.porosity, o.bonds, o.locked_in_stress, tests, o.mc.valid ? "true" : "false", o.mc.cohesion,
                     o.mc.friction_angle_deg, o.mc.r2, seconds, ranks);
}

void plot_compression(const std::filesystem::path& out) {
  // Debian's interpreter, where python3-matplotlib installs (a PATH python may lack it);
  // results do not depend on the plot.
  const std::string cmd = fmt::format("/usr/bin/python3 \"{}/tools/plot_compression.py\" \"{}\" > /dev/null 2>&1",
                                      ROCKDEM_SOURCE_DIR, out.string());
  if (std::system(cmd.c_str()) == 0) log::info("plot: {}", (out / "stress_strain.png").string());
}

int run_compression(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const LabSetup setup = read_lab_setup(cfg, ctx.seed);
  cfg.check_unknown();
  write_run_info(ctx.comm, ctx.out, cfg, "compression", ctx.seed, ctx.command_line);
  Lab lab(ctx, setup);
  CsvWriter curves((ctx.out / "curves.csv").string(), curve_columns(), ctx.comm.root());
  CsvWriter cracks((ctx.out / "cracks.csv").string(), crack_columns(), ctx.comm.root());
  const LabOutcome o = lab.run(setup.micro, curves, cracks);
  const std::string table = timing_report(lab.engine(), lab.engine().step_index());
  if (ctx.comm.root()) {
    log::info("{}", table);
    write_text_atomic(ctx.out / "timing.txt", table);
    write_text_atomic(ctx.out / "summary.json", lab_summary_json(o, lab.elapsed(), ctx.comm.size));
    const std::string t1 = table1_markdown(o);
    write_text_atomic(ctx.out / "table1.md", t1);
    log::info("\n{}", t1);
    plot_compression(ctx.out);
  }
  log::info("results in {}", ctx.out.string());
  return 0;
}

}  // namespace rockdem

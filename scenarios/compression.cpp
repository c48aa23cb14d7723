// Scenario `compression`: the study's virtual lab (Pan et al. 2024, section 2.2):
// genesis of a bonded 50 x 100 mm cylinder (pack, then parallel bonds on the contacts),
// then a UCS test (sigma3 = 0) and triaxial tests at each test.confinements value, all
// from the same specimen; E, nu, UCS and, over confinements, the Mohr-Coulomb cohesion
// and friction angle, reported next to Table 1 of the study.
#include "io/log.hpp"
#include "scenarios/blocks/lab.hpp"
#include "scenarios/blocks/scenario_run.hpp"

namespace rockdem {

int run_compression(RunContext& ctx) {
  const LabSetup setup = read_lab_setup(ctx.cfg, ctx.seed);
  const ScenarioRun run(ctx, "compression");
  Lab lab(ctx, setup);
  CsvWriter curves((ctx.out / "curves.csv").string(), curve_columns(), ctx.comm.root());
  CsvWriter cracks((ctx.out / "cracks.csv").string(), crack_columns(), ctx.comm.root());
  const LabOutcome o = lab.run(setup.micro, curves, cracks);
  run.write_timing(lab.engine(), lab.engine().step_index());
  run.write_json("summary.json", lab_summary(o, lab.elapsed(), ctx.comm.size));
  const std::string t1 = table1_markdown(o);
  run.write_text("table1.md", t1);
  log::info("\n{}", t1);
  run.plot("plot_compression.py", "stress_strain.png");
  return run.finish();
}

}  // namespace rockdem

// Scenario `pack`: the PFC genesis of a specimen (physics.md §3.7 steps 1-3).
//  1. particles on a jittered lattice inside the container at a reduced radius scale;
//  2. radius expansion in stages to the true radii (target porosity), frictionless;
//  3. cycling to equilibrium, then servo control of the walls to a small isotropic
//     stress until the stresses are within tolerance and the unbalanced-force ratio is low.
// Writes timeseries.csv, summary.json, packing.txt, snapshots and the timing table.
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "io/checkpoint/checkpoint.hpp"
#include "io/checkpoint/checkpointer.hpp"
#include "io/csv.hpp"
#include "io/log.hpp"
#include "io/packing_io.hpp"
#include "io/snapshot.hpp"
#include "scenarios/blocks/container.hpp"
#include "scenarios/blocks/genesis.hpp"
#include "scenarios/blocks/progress.hpp"
#include "scenarios/blocks/scenario_run.hpp"
#include "scenarios/scenario.hpp"

namespace rockdem {

int run_pack(RunContext& ctx) {
  Config& cfg = ctx.cfg;
  const ParticleSpec spec = read_particle_spec(cfg);
  EngineSettings es = read_engine_settings(cfg);
  PackSettings ps = read_pack_settings(cfg);
  const bool lammps_data = cfg.get_bool("output.lammps_data", false);
  const CheckpointSettings cks = read_checkpoint_settings(cfg, ctx.out);
  cfg.check_unknown();

  // A restart is checked before anything is written: the file must be a usable checkpoint
  // and the configuration may differ only in the overridable keys.
  std::string restart_path;
  if (!ctx.restart.empty()) {
    restart_path = ctx.restart == "latest" ? latest_checkpoint(cks.dir) : ctx.restart;
    const CheckpointSummary sum = read_checkpoint_summary(ctx.comm, restart_path, false);
    if (sum.scenario != "pack")
      throw CheckpointError(
          fmt::format("checkpoint {}: written by scenario '{}', not 'pack'", restart_path, sum.scenario));
    check_restart_config(restart_path, sum.config_toml, cfg.resolved_toml());
  }
  const ScenarioRun run(ctx, "pack");

  es.domain = Box{};
  es.radius_hint = spec.radius_max;
  Engine e(ctx.comm, es);
  Container box(e, ps.shape, ps.size, ps.wall_fric);
  double scale0 = 0.0;
  std::uint64_t seed = ctx.seed;
  PackPosition from;
  if (restart_path.empty()) {
    e.set_domain(box.bounding_box(2.0 * spec.radius_max));
    scale0 = box.generate(e, spec, ps.porosity, seed);
    log::info("pack: {} particles in a {} of {:.4g} x {:.4g} x {:.4g} m, initial radius scale {:.3f}, {} ranks",
              ctx.comm.sum(static_cast<long>(e.particles().n_owned)),
              ps.shape == Container::Shape::kCylinder ? "cylinder" : "box", ps.size.x(), ps.size.y(), ps.size.z(),
              scale0, ctx.comm.size);
    e.initialize();
  } else {
    const RestoreReport rr = restore_checkpoint(e, restart_path);
    seed = rr.meta.seed;
    from = PackPosition::from_state(rr.meta.state);
    scale0 = rr.meta.state.get("pack.scale0");
    log::info(
        "pack: restarted from {} (step {}, t = {:.6g} s, {} particles, written on {} ranks, now {}{}): read "
        "{:.2f} MB in {:.3f} s = {:.1f} MB/s",
        restart_path, rr.step, rr.time, rr.particles, rr.ranks_written, ctx.comm.size,
        rr.same_partition ? ", same partition" : ", repartitioned with METIS", rr.bytes / 1e6, rr.seconds,
        rr.seconds > 0 ? rr.bytes / 1e6 / rr.seconds : 0.0);
    log::info("pack: resuming stage {} (growth step {}, {} steps into it)", from.stage, from.growth, from.steps_done);
    if (from.stage == 4) {
      log::info("pack: the checkpoint is of a finished run; nothing to do");
      return 0;
    }
  }

  PackRecorder rec(ctx, e, box, restart_path.empty() ? -1 : e.step_index());
  SnapshotSeries snaps((ctx.out / "snapshots").string(), "particles");
  if (!restart_path.empty()) snaps.resume(ctx.comm, e.step_index());
  Checkpointer ck(ctx.comm, cks, CheckpointMeta{"pack", cfg.resolved_toml(), seed, {}, {}});
  ck.start(e);
  PackResult res = run_pack_stages(e, box, spec, ps, scale0, seed, rec, snaps, &ck, from);
  if (res.stopped) {
    run.write_timing(e, e.step_index());
    log::info("pack: stopped on {} at step {} (t = {:.6g} s); checkpoint {}", ck.stop_reason(), e.step_index(),
              e.time(), ck.last_path());
    log::info("pack: continue with: rockdem run <the same file> --restart latest   (exit code {})", kExitStopped);
    return kExitStopped;
  }

  const double loop = rec.elapsed();
  {
    const ScopedPhase output(e.timers(), Phase::kOutput);
    snaps.write(ctx.comm, e.particles(), e.step_index(), e.time());
    write_packing(ctx.comm, e.particles(), (ctx.out / "packing.txt").string());
    if (lammps_data) {
      const Box bb = box.bounding_box(0.0);
      const double lo[3] = {bb.lo.x(), bb.lo.y(), bb.lo.z()}, hi[3] = {bb.hi.x(), bb.hi.y(), bb.hi.z()};
      write_lammps_data(ctx.comm, e.particles(), (ctx.out / "packing.lammps").string(), spec.density, lo, hi);
    }
  }
  run.write_timing(e, e.step_index());
  const GlobalStats g = e.stats();
  const ContainerState cs = box.measure(e, g.ball_volume);
  run.write_json("summary.json", Json{{"particles", g.particles},
                                      {"porosity", cs.porosity},
                                      {"coordination", g.coordination()},
                                      {"mean_stress_Pa", cs.mean_stress()},
                                      {"sigma_lateral_Pa", cs.sigma_lateral},
                                      {"sigma_top_Pa", cs.sigma_top},
                                      {"sigma_bottom_Pa", cs.sigma_bottom},
                                      {"unbalanced_ratio", g.unbalanced_ratio()},
                                      {"converged", res.converged},
                                      {"steps", e.step_index()},
                                      {"simulated_time_s", e.time()},
                                      {"wall_seconds", loop},
                                      {"ranks", ctx.comm.size}});
  log::info(
      "pack: porosity {:.4f}, coordination {:.3f}, mean stress {:.4g} Pa (target {:.4g}), unbalanced ratio {:.2e}{}",
      cs.porosity, g.coordination(), cs.mean_stress(), ps.stress, g.unbalanced_ratio(),
      res.converged ? "" : "  (NOT converged within the step limits)");
  if (cks.at_end) ck.write(e, PackPosition{4, 0, 0, res.converged}.to_state(scale0), "end");
  return run.finish();
}

}  // namespace rockdem

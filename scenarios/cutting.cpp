// Scenario `cutting`: a linear cut by disc cutters over a bonded rock block (physics.md §10.5,
// §13): genesis of the block in a box, bonding, the top wall taken away (the free surface) and
// the lateral walls held at the confining pressure; then cut.cutters cutters at spacing
// cut.spacing roll along x at cut.speed, cut.penetration below the surface, optionally at a
// fixed tip temperature conducting into the rock in real time. Records the forces on every
// cutter in its own frame (forces.csv), the broken bonds (cracks.csv), snapshots of the balls
// and the cutters, and summarises the mean normal force over the steady window, peaks, the
// rolling coefficient, the specific energy, the CSM estimate and the chips (summary.json).
// Every stage checkpoints and resumes (scenarios/blocks/stage_log.hpp; what the journal holds
// for each stage: scenarios/cutting/cut_position.hpp).
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "core/cutter_profile.hpp"
#include "io/checkpoint/checkpointer.hpp"
#include "io/csv.hpp"
#include "io/log.hpp"
#include "io/mesh_vtk.hpp"
#include "io/snapshot.hpp"
#include "io/stl.hpp"
#include "parallel/bond_clusters.hpp"
#include "scenarios/blocks/fabric_report.hpp"
#include "scenarios/blocks/loading_test.hpp"
#include "scenarios/blocks/progress.hpp"
#include "scenarios/blocks/scenario_run.hpp"
#include "scenarios/blocks/specimen_genesis.hpp"
#include "scenarios/blocks/stage_log.hpp"
#include "scenarios/cutting/chips.hpp"
#include "scenarios/cutting/crack_section.hpp"
#include "scenarios/cutting/csm_estimate.hpp"
#include "scenarios/cutting/cut_config.hpp"
#include "scenarios/cutting/cut_heating.hpp"
#include "scenarios/cutting/cut_position.hpp"
#include "scenarios/cutting/cut_statistics.hpp"
#include "scenarios/cutting/cutter_dwell.hpp"
#include "scenarios/cutting/cutter_set.hpp"
#include "scenarios/cutting/heated_zone.hpp"
#include "scenarios/cutting/rock_block.hpp"
#include "scenarios/cutting/study_cuts.hpp"

namespace rockdem {

namespace {

constexpr double kZeroC = 273.15;  // [K]

// Steps the stage in progress until `k` reaches `total`; after each step the log may write a
// checkpoint with the stage's position at() or stop the run (RunStopped).
void run_steps(Engine& e, StageLog& stages, long& k, long total, const std::function<Json()>& at) {
  while (k < total) {
    e.step();
    ++k;
    stages.step(e, at);
  }
}

// Stage "bond": the packing back, the material's contact law (its friction replaces the
// genesis' pack.fric), bonds, then cut.relax_steps steps in the closed box (as Lab::bond does
// for the lab's cylinders). After it, the engine holds the material's laws and the skin bonding
// set, also when a restart finds the stage finished.
BlockState bond_block(Engine& e, const Container& box, const SpecimenGenesis& genesis, const CuttingSetup& s,
                      StageLog& stages) {
  e.set_contact_law(s.engine.contact);
  const Json* done = stages.finished("bond");
  const bool resuming = stages.resuming("bond");
  BlockState b;
  long k = 0;
  if (done || resuming) {
    b = BlockState::from_json(done ? *done : stages.position().at("block"));
    e.set_bond_law(s.bond);
    e.set_skin(b.skin);
    if (done) return b;
    k = stages.position().at("steps").get<long>();
    stages.restore(e);
  } else {
    b.genesis_seconds = genesis.elapsed();
    genesis.restore();
    box.stop(e);  // the packing was saved with the genesis servo's last wall velocities
    e.step();     // rebuild: stiffnesses from the material's moduli
    b.bonds = e.install_bonds(s.bond);
    b.skin = e.settings().skin;
    e.request_rebuild();
  }
  stages.begin("bond");
  run_steps(e, stages, k, s.cut.relax_steps, [&] { return Json{{"steps", k}, {"block", b.to_json()}}; });
  const GlobalStats g = e.stats();
  b.particles = g.particles;
  b.porosity = box.measure(e, g.ball_volume).porosity;
  stages.finish("bond", b.to_json());
  return b;
}

// Stage "settle": the top taken away (the free surface), the lateral walls servoed to the
// confinement over their faces up to the surface (or fixed when it is 0), cut.settle_steps
// steps. The confinement's hook stays for the cut.
void settle_block(Engine& e, const Container& box, RockBlock& block, const CutSettings& c, StageLog& stages,
                  BlockState& b, std::vector<ScopedHook>& hooks) {
  const Json* done = stages.finished("settle");
  long k = 0;
  if (done) {
    b = BlockState::from_json(*done);
  } else if (stages.resuming("settle")) {
    b = BlockState::from_json(stages.position().at("block"));
    k = stages.position().at("steps").get<long>();
    stages.restore(e);
  } else {
    b.base_balls = block.fix_base_layer();
    block.open_top();
    b.confine_height = block.surface_height();
    if (c.confinement == 0.0) box.stop(e);
  }
  if (c.confinement > 0.0)
    hooks.emplace_back(e, HookPoint::kAfterForces, "confinement",
                       block.confinement_hook({c.confinement, c.servo_alpha, c.servo_vmax}, b.confine_height));
  if (!done) {
    stages.begin("settle");
    run_steps(e, stages, k, c.settle_steps, [&] { return Json{{"steps", k}, {"block", b.to_json()}}; });
    b.surface = block.surface_height();
    b.lateral_stress = block.lateral_stress(b.surface);
    b.entry_x = block.entry_x();
    stages.finish("settle", b.to_json());
    log::info(
        "block: {} particles, porosity {:.4f}, {} bonds ({:.2f} per particle), {} base balls fixed, surface at "
        "{:.2f} mm, lateral stress {:.4g} MPa (target {:.4g}), dt {:.3e} s",
        b.particles, b.porosity, b.bonds, 2.0 * b.bonds / std::max(1L, b.particles), b.base_balls, b.surface * 1e3,
        b.lateral_stress / 1e6, c.confinement / 1e6, e.dt());
  }
}

// The cutter mesh: the generated CCS profile or the STL file, and its rim radius.
MeshWall cutter_prototype(const CutterSettings& c, double& radius) {
  if (c.stl.empty()) {
    radius = 0.5 * c.profile.diameter;
    return MeshWall::make(make_cutter_mesh(c.profile), describe(c.profile));
  }
  TriangleMesh m = read_stl(c.stl);
  for (Vec3& v : m.vertices) v *= c.stl_scale;
  MeshWall w = MeshWall::make(std::move(m), "STL " + c.stl);
  radius = w.geometry->radius();
  return w;
}

// Cutter k of n at y = (k - (n-1)/2) S, centred across the block; the centre starts with the
// disc's front (the rim a chord c = sqrt(2 R p - p^2) ahead of the centre at the surface) one
// largest ball radius outside the entry face.
std::vector<LinearTrack> cut_tracks(const CutSettings& c, double radius, double entry_x, double surface,
                                    double margin) {
  const double chord = std::sqrt(2.0 * radius * c.penetration - c.penetration * c.penetration);
  std::vector<LinearTrack> t(static_cast<std::size_t>(c.cutters));
  for (int k = 0; k < c.cutters; ++k) {
    t[k].radius = radius;
    t[k].speed = c.speed;
    t[k].start = Vec3(entry_x - chord - margin, (k - 0.5 * (c.cutters - 1)) * c.spacing,
                      surface - c.penetration + radius);
  }
  return t;
}

std::vector<std::string> force_columns(int n) {
  std::vector<std::string> c{"step", "time", "travel"};
  for (int k = 0; k < n; ++k)
    for (const char* q : {"FN", "FR", "FS", "Mt", "Mb", "Mz", "contacts", "T_touch_mean", "T_touch_max", "penetration"})
      c.push_back(fmt::format("cutter{}_{}", k, q));
  for (const char* q : {"broken_tension", "broken_shear", "lateral_stress"}) c.push_back(q);
  return c;
}

// forces.csv rows, and the history the statistics need: the samples, the work of the cutter
// forces, the penetrations. The history is kept as its own rows too (CutPosition::history), so
// that a restart rebuilds it exactly from the journal.
class CutRecorder {
 public:
  // `history`: the rows a restart's journal holds (none in a fresh cut).
  CutRecorder(const CutterSet& cutters, CsvWriter& forces, double entry_x, double penetration,
              const std::vector<std::vector<double>>& history)
      : cutters_(cutters),
        forces_(forces),
        entry_x_(entry_x),
        penetration_(penetration),
        samples_(static_cast<std::size_t>(cutters.size())),
        equivalent_(samples_.size()),
        work_(samples_.size(), 0.0),
        penetrations_(samples_.size()) {
    for (const auto& row : history) add(row);
  }

  // Collective. t: time since the cut began; broken: bonds broken since then (tension, shear).
  void record(Engine& e, double t, long broken_t, long broken_s, double lateral_stress) {
    std::vector<double> row{static_cast<double>(e.step_index()), e.time(), 0.0};
    std::vector<double> kept{e.time(), 0.0};
    for (int k = 0; k < cutters_.size(); ++k) {
      const CutterLoad l = cutters_.load(k, t);
      const TouchTemperature tt = cutters_.touching_temperature(k);
      const double travel = linear_pose(cutters_.track(k), t).centre.x() - entry_x_;
      const double pen = penetration_ - cutters_.height_offset(k);
      row[2] = kept[1] = travel;
      row.insert(row.end(), {l.normal, l.rolling, l.side, l.moment.x(), l.moment.y(), l.moment.z(),
                             static_cast<double>(l.contacts), tt.mean, tt.max, pen});
      kept.insert(kept.end(), {l.normal, l.rolling, l.side, l.moment.y(), tt.max, pen});
    }
    row.insert(row.end(), {static_cast<double>(broken_t), static_cast<double>(broken_s), lateral_stress});
    add(kept);
    const ScopedPhase output(e.timers(), Phase::kOutput);
    forces_.row(row);
  }
  const std::vector<std::vector<double>>& history() const { return history_; }
  const std::vector<CutSample>& samples(int k) const { return samples_[k]; }
  // The same with the rolling force of the energy balance, F_R - M_b / R.
  const std::vector<CutSample>& equivalent(int k) const { return equivalent_[k]; }
  double work(int k) const { return work_[k]; }
  // Mean penetration of cutter k over the window (the set one under penetration control).
  double mean_penetration(int k, const Window& w) const {
    double n = 0.0, sum = 0.0;
    for (const auto& [travel, pen] : penetrations_[k])
      if (travel >= w.from && travel <= w.to) n += 1.0, sum += pen;
    return n > 0.0 ? sum / n : penetration_;
  }
  double touch_max() const { return t_touch_max_; }

 private:
  // One history row (CutPosition::history) into the statistics' samples.
  void add(const std::vector<double>& row) {
    const double time = row[0], travel = row[1];
    for (int k = 0; k < cutters_.size(); ++k) {
      const double* c = &row[2 + 6 * static_cast<std::size_t>(k)];
      const double normal = c[0], rolling = c[1], side = c[2], moment_b = c[3], touch_max = c[4], pen = c[5];
      penetrations_[k].push_back({travel, pen});
      // The spin is prescribed (v / R), so the contacts' moment about the axle M_b is work the
      // drive does too: per unit travel the cutter takes F_R - M_b / R (physics.md §13.1), the
      // rolling force of the energy balance. The normal force does no work (penetration control).
      const double f_eq = rolling - moment_b / cutters_.track(k).radius;
      auto& eq = equivalent_[k];
      if (!eq.empty()) work_[k] += 0.5 * (f_eq + eq.back().rolling) * (travel - eq.back().travel);
      samples_[k].push_back({time, travel, normal, rolling, side});
      eq.push_back({time, travel, normal, f_eq, side});
      t_touch_max_ = std::max(t_touch_max_, touch_max);
    }
    history_.push_back(row);
  }

  const CutterSet& cutters_;
  CsvWriter& forces_;
  double entry_x_, penetration_;
  std::vector<std::vector<double>> history_;
  std::vector<std::vector<CutSample>> samples_, equivalent_;
  std::vector<double> work_;                                          // of the drive, translation and spin [J]
  std::vector<std::vector<std::pair<double, double>>> penetrations_;  // (travel, penetration)
  double t_touch_max_ = 0.0;
};

Json force_json(const ForceStats& f) { return {{"mean_N", f.mean}, {"sd_N", f.sd}, {"peak_N", f.peak}}; }

Json csm_json(const CsmEstimate& c) {
  return {{"contact_angle_rad", c.contact_angle},     {"base_pressure_Pa", c.base_pressure},
          {"total_force_N", c.total_force},           {"normal_force_N", c.normal_force},
          {"rolling_force_N", c.rolling_force},       {"rolling_coefficient", c.rolling_coefficient},
          {"specific_energy_J_m3", c.specific_energy}};
}

Json chips_json(const ChipSummary& c) {
  return {{"bulk_balls", c.bulk_balls},           {"chips", c.chips},
          {"chip_balls", c.chip_balls},           {"chip_volume_m3", c.chip_volume},
          {"largest_chip_m3", c.largest_chip},    {"crushed_balls", c.crushed_balls},
          {"crushed_volume_m3", c.crushed_volume}};
}

// The cut's breaks (cracks.csv, read back on the root: it holds those before a restart too) in
// the section. Only the root's result is complete (the other ranks see no breaks); only the root
// writes it.
CrackSection cut_crack_section(const RunContext& ctx, const CrackSectionSettings& cs, double t0) {
  std::vector<CrackPoint> points;
  if (ctx.comm.root()) points = crack_points_since(read_csv((ctx.out / "cracks.csv").string()), t0);
  return crack_section(points, cs);
}

}  // namespace

// Stage "zone" (reading (c)): the heated zone along the tracks and its strains, before the cut.
// It writes no checkpoint of its own: a run stopped inside it resumes from the settling's.
Json heat_zone_stage(Engine& e, const std::vector<LinearTrack>& tracks, double surface, const HeatedZoneSettings& z,
                     StageLog& stages) {
  if (const Json* done = stages.finished("zone")) return *done;
  std::vector<double> ys;
  for (const LinearTrack& t : tracks) ys.push_back(t.start.y());
  stages.begin("zone");
  const HeatedZoneOutcome o = apply_heated_zone(e, ys, surface, z);
  Json j = heated_zone_json(o, z);
  stages.finish("zone", j);
  return j;
}

// Stage "dwell" (reading (b)): the cutters resting on the rock before the cut, at the travel
// asked for or the middle of the steady window. Like "zone" it writes no checkpoint of its own.
Json dwell_stage(Engine& e, CutterSet& cutters, const BlockState& b, double block_length, const CutSettings& c,
                 CutterDwellSettings d, StageLog& stages) {
  if (const Json* done = stages.finished("dwell")) return *done;
  const Window w = steady_window(block_length, cutters.track(0).radius, c.penetration);
  if (!d.travel) d.travel = 0.5 * (w.from + w.to);
  // The centres start at travel start.x - entry_x (cut_tracks) and move at the cutting speed.
  const double t_pose = (*d.travel - (cutters.track(0).start.x() - b.entry_x)) / c.speed;
  stages.begin("dwell");
  // The tracks hold the tips at the penetration: raised by penetration - depth.
  const CutterDwellOutcome o = dwell_cutters(e, cutters, t_pose, c.penetration - d.depth, d);
  Json j = cutter_dwell_json(o, d);
  stages.finish("dwell", j);
  return j;
}

int run_cutting(RunContext& ctx) {
  const CuttingSetup s = read_cutting_setup(ctx.cfg, ctx.seed);
  const CutSettings& c = s.cut;
  // The cutter mesh first: a penetration it cannot take is refused before the genesis.
  double radius = 0.0;
  const MeshWall proto = cutter_prototype(s.cutter, radius);
  if (c.penetration >= radius)
    throw ConfigError(
        fmt::format("key 'cut.penetration' = {}: must be below the cutter radius {}", c.penetration, radius));
  const CutHeating heating = read_cut_heating(ctx.cfg);
  std::optional<HeatedZoneSettings> zone;
  if (heating == CutHeating::kZone)
    zone = read_heated_zone_settings(ctx.cfg, s.spec.temperature, s.cutter.temperature, s.cutter.profile.tip_width);
  std::optional<CutterDwellSettings> dwell;
  if (heating == CutHeating::kDwell)
    dwell = read_cutter_dwell_settings(ctx.cfg, s.spec.temperature, s.cutter.temperature, s.spec.radius_min);
  StageLog stages(ctx, "cutting", read_checkpoint_settings(ctx.cfg, ctx.out));
  const ScenarioRun run(ctx, "cutting");
  CsvWriter& forces = stages.csv("forces.csv", force_columns(c.cutters));
  CsvWriter& cracks = stages.csv("cracks.csv", crack_columns());

  // The block: genesis at the soft genesis modulus in the closed box, as the lab's specimens.
  EngineSettings es = s.engine;
  es.contact.fric = s.genesis.fric;
  es.radius_hint = s.spec.radius_max;
  Engine e(ctx.comm, es);
  Container box(e, Container::Shape::kBox, s.pack.size, s.pack.wall_fric);
  RockBlock block(e, box);
  SpecimenGenesis genesis(ctx, e, box, GenesisSetup{s.spec, s.pack, s.genesis.emod, s.mass_scale, s.heat_capacity},
                          s.genesis.for_emod, &stages);
  std::vector<ScopedHook> hooks;
  hooks.reserve(3);
  BlockState b = bond_block(e, box, genesis, s, stages);
  settle_block(e, box, block, c, stages, b, hooks);
  if (c.hold_end_faces) block.hold_end_faces();  // fresh or resumed: the flag is not in checkpoints

  // The cutters, their tracks and their drive. A restart inside the cut makes them before the
  // engine is restored: its checkpoint holds them among its walls.
  const std::vector<LinearTrack> tracks = cut_tracks(c, radius, b.entry_x, b.surface, s.spec.radius_max);
  const Json zone_result = zone ? heat_zone_stage(e, tracks, b.surface, *zone, stages) : Json(nullptr);
  // Under reading (c) the heat is in the rock already: the cutters conduct nothing.
  const bool conducting = heating != CutHeating::kZone && s.cutter.temperature.has_value();
  CutterSet cutters(e, proto, tracks, s.cutter.fric, conducting ? s.cutter.temperature : std::nullopt);
  const Json dwell_result = dwell ? dwell_stage(e, cutters, b, block.length(), c, *dwell, stages) : Json(nullptr);
  if (conducting && e.settings().thermal.couple_every == 0) e.set_thermal_coupling(1);
  CutPosition pos;
  const bool resumed = stages.resuming("cut");
  if (resumed) {
    pos = CutPosition::from_json(stages.position());
    stages.restore(e);
    cutters.set_servo_state({pos.servo_height, pos.servo_vz});
  } else {
    const GlobalStats g0 = e.stats();
    pos.t0 = e.time();
    pos.step0 = e.step_index();
    pos.broken_tension0 = g0.broken_tension;
    pos.broken_shear0 = g0.broken_shear;
  }
  const double t0 = pos.t0;
  hooks.emplace_back(e, HookPoint::kBeforeStep, "cutter_motion", cutters.drive_hook(t0));
  if (c.force_control)
    hooks.emplace_back(e, HookPoint::kAfterForces, "cutter_force_servo",
                       cutters.force_servo_hook({c.normal_force, c.force_alpha, c.force_vmax}));
  const long steps_estimate = std::lround(c.length / (c.speed * e.dt()));
  log::info(
      "cut: {} cutter(s) of radius {:.4g} mm at spacing {:.4g} mm, penetration {:.3g} mm, speed {:.3g} m/s over "
      "{:.4g} mm, confinement {:.3g} MPa, {}{}; about {} steps of {:.3e} s",
      c.cutters, radius * 1e3, c.spacing * 1e3, c.penetration * 1e3, c.speed, c.length * 1e3, c.confinement / 1e6,
      c.force_control ? fmt::format("force control at F_N = {:.4g} kN, ", c.normal_force / 1e3) : std::string(),
      conducting ? fmt::format("tip at {:.0f} C ({}real-time conduction, thermal.couple_every = {})",
                               *s.cutter.temperature - kZeroC,
                               dwell ? fmt::format("a dwell of {:.4g} s, then ", dwell->time) : std::string(),
                               e.settings().thermal.couple_every)
      : zone     ? fmt::format("tip at {:.0f} C as a heated zone along the tracks (reading (c), t_h = {:.4g} s)",
                               *s.cutter.temperature - kZeroC, zone->time)
                 : std::string("no heat"),
      steps_estimate, e.dt());

  // The cut (after a restart, its part from the checkpoint on: timing and progress).
  e.timers().reset();
  const long step0 = pos.step0, done0 = e.step_index() - step0;
  const long broken_t0 = pos.broken_tension0, broken_s0 = pos.broken_shear0;
  CutRecorder rec(cutters, forces, b.entry_x, c.penetration, pos.history);
  pos.history.clear();  // the recorder keeps it from here
  SnapshotSeries snaps((ctx.out / "snapshots").string(), "cut");
  std::vector<MeshSeries> meshes;
  for (int k = 0; k < cutters.size(); ++k)
    meshes.emplace_back((ctx.out / "snapshots").string(), fmt::format("cutter{}", k));
  if (resumed) {
    snaps.resume(ctx.comm, stages.restart_step());
    for (MeshSeries& m : meshes) m.resume(ctx.comm, stages.restart_step());
  }
  auto snapshot = [&]() {
    const ScopedPhase output(e.timers(), Phase::kOutput);
    snaps.write(e.comm(), e.particles(), e.step_index(), e.time());
    for (int k = 0; k < cutters.size(); ++k)
      meshes[k].write(e.comm(), std::get<MeshWall>(e.walls()[cutters.wall(k)].shape), e.step_index(), e.time());
    pos.last_snapshot = e.step_index();
  };
  if (!resumed) snapshot();
  Progress progress("cut", steps_estimate - done0, c.progress_seconds);
  // Where the cut is, at a checkpoint.
  auto position = [&] {
    CutPosition p = pos;
    const CutterSet::ServoState servo = cutters.servo_state();
    p.servo_height = servo.height;
    p.servo_vz = servo.vz;
    p.cut_seconds = pos.cut_seconds + progress.elapsed();
    p.history = rec.history();
    return p.to_json();
  };
  stages.begin("cut");
  while (c.speed * (e.time() - t0) < c.length) {
    e.step();
    const long done = e.step_index() - step0;
    if (done % c.record_every == 0) {
      const GlobalStats g = e.stats();
      rec.record(e, e.time() - t0, g.broken_tension - broken_t0, g.broken_shear - broken_s0,
                 block.lateral_stress(b.surface));
      write_breaks(e, 0, std::nullopt, cracks);
      progress.set_total(done - done0 + std::lround((c.length - c.speed * (e.time() - t0)) / (c.speed * e.dt())));
      const CutterLoad l = cutters.load(0, e.time() - t0);
      progress.update(done - done0, e.time(),
                      fmt::format("moved {:.1f} mm  F_N {:.4g} kN  F_R {:.4g} kN  broken {}",
                                  (c.speed * (e.time() - t0)) * 1e3, l.normal / 1e3, l.rolling / 1e3,
                                  g.broken_tension + g.broken_shear - broken_t0 - broken_s0));
    }
    if (done % c.output_every == 0) snapshot();
    stages.step(e, position);
  }
  if (pos.last_snapshot != e.step_index()) snapshot();
  write_breaks(e, 0, std::nullopt, cracks);
  const long cut_steps = e.step_index() - step0;
  run.write_timing(e, cut_steps - done0);
  const double cut_seconds = pos.cut_seconds + progress.elapsed();
  stages.finish("cut", Json::object());

  // What the cut did.
  const GlobalStats g1 = e.stats();
  const BondClusters clusters = find_bond_clusters(e.particles(), e.pairs(), e.comm());
  const ChipSummary chips = summarize_chips(clusters, b.porosity);
  const Window w = steady_window(block.length(), radius, c.penetration);
  // The section across the tracks (Fig. 15) and the fabric (Figs. 16-17): the rock the cutter
  // centres passed over in the steady window, after the cut.
  CrackSectionSettings cs;
  cs.x_from = b.entry_x + w.from;
  cs.x_to = b.entry_x + w.to;
  cs.surface = b.surface;
  for (const LinearTrack& t : tracks) cs.track_y.push_back(t.start.y());
  cs.spacing = c.spacing;
  cs.tip_width = s.cutter.profile.tip_width;
  cs.y_from = block.y_low();
  cs.y_to = block.y_low() + block.width();
  cs.strip = 2.0 * s.spec.radius_max;
  const CrackSection section = cut_crack_section(ctx, cs, t0);
  const double inf = std::numeric_limits<double>::infinity();
  const ContactFabric fabric = global_contact_fabric(e, Vec3(cs.x_from, -inf, -inf), Vec3(cs.x_to, inf, inf));
  {
    CsvWriter fab((ctx.out / "fabric.csv").string(), fabric_columns(), ctx.comm.root());
    write_fabric_rows(fabric, fab);
  }
  // The penetration the energies and the CSM estimate are for: the set one, or under force
  // control the mean over the window (and over the cutters for the CSM estimate).
  std::vector<double> pen(static_cast<std::size_t>(cutters.size()));
  double pen_mean = 0.0;
  for (int k = 0; k < cutters.size(); ++k) pen_mean += (pen[k] = rec.mean_penetration(k, w)) / cutters.size();
  CsmInput ci = s.csm;
  ci.radius = radius;
  ci.tip_width = s.cutter.profile.tip_width;
  ci.penetration = std::clamp(pen_mean, 1e-6 * radius, 0.999 * radius);
  ci.spacing = c.spacing;
  const CsmEstimate csm = csm_estimate(ci);
  Json per = Json::array();
  std::string table =
      "| cutter | MNF (kN) | peak F_N (kN) | mean F_R (kN) | mean F_R - M_b/R (kN) | mean F_S (kN) | RC | SE A "
      "(MJ/m^3) | SE A of the work (MJ/m^3) | SE C (MJ/m^3) |\n|---|---|---|---|---|---|---|---|---|---|\n";
  double work = 0.0;
  for (int k = 0; k < cutters.size(); ++k) {
    const CutStatistics st = cut_statistics(rec.samples(k), w);
    const CutStatistics eq = cut_statistics(rec.equivalent(k), w);
    const double se_a = specific_energy_rolling(st.rolling.mean, c.spacing, pen[k]);
    const double se_w = specific_energy_rolling(eq.rolling.mean, c.spacing, pen[k]);
    const double se_c = specific_energy_teale(st.normal.mean, st.rolling.mean, c.spacing, pen[k], w.to - w.from);
    work += rec.work(k);
    per.push_back({{"cutter", k},
                   {"y_m", tracks[k].start.y()},
                   {"samples", st.samples},
                   {"mean_penetration_m", pen[k]},
                   {"normal", force_json(st.normal)},
                   {"rolling", force_json(st.rolling)},
                   {"rolling_energy_balance", force_json(eq.rolling)},
                   {"side", force_json(st.side)},
                   {"mean_normal_force_N", st.normal.mean},
                   {"rolling_coefficient", st.rolling_coefficient},
                   {"rolling_coefficient_energy_balance", eq.rolling_coefficient},
                   {"specific_energy_A_J_m3", se_a},
                   {"specific_energy_A_work_J_m3", se_w},
                   {"specific_energy_C_J_m3", se_c},
                   {"work_J", rec.work(k)}});
    table += fmt::format("| {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.3f} | {:.4g} | {:.4g} | {:.4g} |\n", k,
                         st.normal.mean / 1e3, st.normal.peak / 1e3, st.rolling.mean / 1e3, eq.rolling.mean / 1e3,
                         st.side.mean / 1e3, st.rolling_coefficient, se_a / 1e6, se_w / 1e6, se_c / 1e6);
  }
  table += fmt::format("| CSM estimate | {:.4g} | - | {:.4g} | - | - | {:.3f} | {:.4g} | - | - |\n",
                       csm.normal_force / 1e3, csm.rolling_force / 1e3, csm.rolling_coefficient,
                       csm.specific_energy / 1e6);
  table += study_cuts_markdown(c.penetration, c.spacing);
  const long broken_t = g1.broken_tension - broken_t0, broken_s = g1.broken_shear - broken_s0;
  const double se_b = specific_energy_broken(work, chips.detached_volume());
  log::info(
      "\nsteady window: travel {:.1f} to {:.1f} mm\n{}\nbroken bonds {} tension + {} shear; {} chips ({:.4g} cm^3, "
      "largest {:.4g} cm^3), {} crushed balls ({:.4g} cm^3); SE B (work of the cutters / detached volume) {:.4g} MJ/m^3",
      w.from * 1e3, w.to * 1e3, table, broken_t, broken_s, chips.chips, chips.chip_volume * 1e6,
      chips.largest_chip * 1e6, chips.crushed_balls, chips.crushed_volume * 1e6, se_b / 1e6);
  if (w.empty() || rec.samples(0).empty() || cut_statistics(rec.samples(0), w).samples == 0)
    log::warn("cut: no sample in the steady window (block too short for this cutter and penetration?)");

  Json js{{"particles", b.particles},
          {"bonds_installed", b.bonds},
          {"porosity", b.porosity},
          {"base_balls_fixed", b.base_balls},
          {"end_walls", c.hold_end_faces ? "held" : "servo"},
          {"block_m", {block.length(), block.width(), b.surface}},
          {"ball_radius_m", {s.spec.radius_min, s.spec.radius_max}},
          {"confinement_Pa", c.confinement},
          {"lateral_stress_before_cut_Pa", b.lateral_stress},
          {"cutters", c.cutters},
          {"cutter_radius_m", radius},
          {"cutter_tip_width_m", s.cutter.profile.tip_width},
          {"cutter_mesh", proto.geometry->source()},
          {"spacing_m", c.spacing},
          {"penetration_m", c.penetration},
          {"control", c.force_control ? "force" : "penetration"},
          {"normal_force_target_N", c.force_control ? Json(c.normal_force) : Json(nullptr)},
          {"speed_m_s", c.speed},
          {"length_m", c.length},
          {"tip_temperature_C", s.cutter.temperature ? Json(*s.cutter.temperature - kZeroC) : Json(nullptr)},
          {"touching_temperature_max_C", conducting ? Json(rec.touch_max() - kZeroC) : Json(nullptr)},
          {"mass_scale", s.mass_scale},
          {"dt_s", e.dt()},
          {"steps", cut_steps},
          {"cut_start_time_s", t0},
          {"steady_window_m", {w.from, w.to}},
          {"per_cutter", per},
          {"csm", csm_json(csm)},
          {"study_table6_same_P_S", study_cuts_json(c.penetration, c.spacing)},
          {"heating", cut_heating_name(heating)},
          {"heated_zone", zone_result},
          {"dwell", dwell_result},
          {"csm_input", {{"ucs_Pa", ci.ucs}, {"tensile_Pa", ci.tensile}, {"C", ci.constant}, {"psi", ci.psi}}},
          {"broken_tension", broken_t},
          {"broken_shear", broken_s},
          {"chips", chips_json(chips)},
          {"specific_energy_B_J_m3", se_b},
          {"crack_section", crack_section_json(section, cs)},
          {"fabric", contact_fabric_json(fabric)},
          {"genesis_seconds", b.genesis_seconds},
          {"cut_seconds", cut_seconds},
          {"ranks", ctx.comm.size}};
  run.write_json("summary.json", js);
  run.write_text("cut.md", "# Linear cut\n\n" + table + "\n## Cracks in the section across the tracks\n\n" +
                               crack_section_markdown(section));
  run.plot("plot_cut.py", "forces.png");
  run.plot("plot_cut_section.py", "crack_section.png");
  run.plot("plot_fabric.py", "fabric.png");
  return run.finish();
}

}  // namespace rockdem

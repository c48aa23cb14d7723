#include "parallel/engine.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "core/bond_install.hpp"
#include "core/neighbor_build.hpp"
#include "core/timestep.hpp"
#include "parallel/migrate.hpp"

namespace rockdem {

Engine::Engine(const Comm& comm, EngineSettings s) : comm_(comm), s_(std::move(s)) {
  warn_ = [root = comm_.root()](const std::string& msg) {
    if (root) std::fputs(("warning: " + msg + "\n").c_str(), stderr);
  };
}

void Engine::set_domain(const Box& domain) {
  if (initialized_) throw std::logic_error("Engine::set_domain after initialize or restore: the cell grid is laid");
  s_.domain = domain;
}

void Engine::set_contact_law(const LinearContactParams& law) {
  s_.contact = law;
  rebuild_requested_ = true;
}

void Engine::set_skin(double skin) {
  s_.skin = skin;
  rebuild_requested_ = true;
}

void Engine::set_timestep(double dt) {
  s_.dt = dt;
  rebuild_requested_ = true;
}

void Engine::set_motion(const MotionParams& motion) { s_.motion = motion; }

void Engine::set_rebalance(int every_rebuilds, double threshold) {
  s_.rebalance_every = every_rebuilds;
  s_.rebalance_threshold = threshold;
}

void Engine::set_thermal_coupling(long every) {
  if (every != s_.thermal.couple_every) coupling_check_pending_ = true;
  s_.thermal.couple_every = every;
}

void Engine::initialize() {
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i) rmax = std::max(rmax, p_.r[i]);
  rmax = std::max(comm_.max(rmax), s_.radius_hint);
  halo_ = 2.0 * rmax + s_.skin;
  decomp_.setup(s_.domain, halo_, comm_);
  const long before = comm_.sum(static_cast<long>(p_.n_owned));
  reset_thermal_reference();  // the initial temperatures are the stress-free state
  hist_.clear(p_.n_owned);
  migrate(p_, hist_, decomp_, comm_);  // to the owners of the uniform partition
  repartition();
  const long after = comm_.sum(static_cast<long>(p_.n_owned));
  if (before != after)
    throw std::runtime_error(fmt::format("particle count changed in initial distribution: {} -> {}", before, after));
  initialized_ = true;
  rebuild();
}

void Engine::repartition() {
  // The live lists index the arrays about to be reshuffled: take their history first.
  if (lists_valid_) {
    extract_history(p_, pairs_, wpairs_, hist_);
    lists_valid_ = false;
  }
  p_.clear_ghosts();
  const auto w = decomp_.count_weights(p_.x, p_.n_owned, comm_);
  const long before = comm_.sum(static_cast<long>(p_.n_owned));
  decomp_.partition(w, comm_);
  st_.counters.migrated += migrate(p_, hist_, decomp_, comm_);
  const long after = comm_.sum(static_cast<long>(p_.n_owned));
  if (before != after)
    throw std::runtime_error(fmt::format("particle count changed in repartition: {} -> {}", before, after));
  ++st_.counters.repartitions;
  rebuild_requested_ = true;
}

void Engine::maybe_rebalance() {
  if (comm_.size == 1 || s_.rebalance_every <= 0) return;
  if (st_.counters.rebuilds % s_.rebalance_every != 0) return;
  const double n = static_cast<double>(p_.n_owned);
  const double avg = comm_.sum(n) / comm_.size;
  const double mx = comm_.max(n);
  if (avg > 0.0 && mx / avg > s_.rebalance_threshold) repartition();
}

void Engine::rebuild() {
  timers_.next(Phase::kNeigh);
  // Lists built on the current particle arrays hold the newest history; otherwise (first
  // build, restart) hist_ already holds it.
  if (lists_valid_) extract_history(p_, pairs_, wpairs_, hist_);
  lists_valid_ = false;
  // The history now holds all the lists must keep; release them so the old lists, the
  // history and its re-sorted copy are never all in memory at once (the run's peak).
  pairs_ = PairList{};
  wpairs_ = WallPairList{};
  p_.clear_ghosts();
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i) rmax = std::max(rmax, p_.r[i]);
  rmax = comm_.max(rmax);
  halo_ = 2.0 * rmax + s_.skin;
  if (halo_ > decomp_.cell_size() * (1.0 + 1e-12)) {
    // Radii grew past what the cell grid was sized for: new grid, new partition.
    decomp_.setup(s_.domain, halo_, comm_);
    st_.counters.migrated += migrate(p_, hist_, decomp_, comm_);
    repartition();
  } else {
    maybe_rebalance();
  }
  timers_.next(Phase::kComm);
  st_.counters.migrated += migrate(p_, hist_, decomp_, comm_);
  timers_.next(Phase::kNeigh);
  sort_owned_by_cell(p_, hist_, decomp_);
  timers_.next(Phase::kComm);
  halo_plan_.build(p_, decomp_, halo_, comm_);
  timers_.next(Phase::kNeigh);
  for (std::size_t i = 0; i < p_.n_owned; ++i) p_.x_build[i] = p_.x[i];
  build_pair_list(p_, s_.skin, s_.contact, hist_, pairs_);
  build_wall_list(p_, s_.skin, walls_, s_.contact, hist_, wpairs_);
  for (Wall& w : walls_) w.moved_since_build = 0.0;
  update_timestep();
  ++st_.counters.rebuilds;
  lists_valid_ = true;
  rebuild_requested_ = false;
  max_disp2_ = 0.0;
  radius_growth_ = 0.0;
  check_thermal_coupling();
}

void Engine::check_thermal_coupling() {
  // Conduction inside the step is an explicit step of N dt over pipes that open and close
  // with the mechanics: it must stay within the thermal stability limit, with the thermal
  // step's own safety factor, for every pipe that may open before the next rebuild (the
  // listed candidates; the lists change only at rebuilds, so checking here covers them).
  // N only sets how often conduction runs (the thermal clock advances N dt per pass), so a
  // too large N is lowered to the largest stable one rather than ending the run.
  coupling_check_pending_ = false;
  const long every = s_.thermal.couple_every;
  if (every <= 0) return;
  const double crit = critical_coupled_thermal_now();
  const double limit = s_.thermal.dt_safety * crit;
  if (static_cast<double>(every) * st_.dt <= limit) return;
  long stable = static_cast<long>(std::floor(limit / st_.dt));  // limit is finite: the test above failed
  while (stable > 0 && static_cast<double>(stable) * st_.dt > limit) --stable;
  if (stable < 1)
    throw std::runtime_error(fmt::format(
        "conduction inside the step (thermal.couple_every) cannot be stable: the mechanical step {:.3e} s "
        "alone exceeds thermal.dt_safety ({:g}) x the critical thermal timestep {:.3e} s of the pipes that may "
        "open before the next rebuild; lower engine.dt or conduct in separate thermal steps (couple_every = 0)",
        st_.dt, s_.thermal.dt_safety, crit));
  warn_(
      fmt::format("thermal.couple_every lowered from {} to {} at step {}: {} x dt = {:.3e} s exceeds "
                  "thermal.dt_safety ({:g}) x the critical thermal timestep {:.3e} s of the pipes that may open "
                  "before the next rebuild",
                  every, stable, st_.step, every, static_cast<double>(every) * st_.dt, s_.thermal.dt_safety, crit));
  s_.thermal.couple_every = stable;
}

void Engine::reduce_wall_loads() {
  const std::size_t nw = walls_.size();
  if (nw == 0) return;
  constexpr std::size_t kPerWall = 9;
  std::vector<double> buf(nw * kPerWall);
  for (std::size_t w = 0; w < nw; ++w) {
    const WallLoad& L = loads_[w];
    double* b = &buf[w * kPerWall];
    b[0] = L.force.x();
    b[1] = L.force.y();
    b[2] = L.force.z();
    b[3] = L.normal;
    b[4] = L.stiffness;
    b[5] = static_cast<double>(L.contacts);
    b[6] = L.moment.x();
    b[7] = L.moment.y();
    b[8] = L.moment.z();
  }
  comm_.sum_in_place(buf);
  for (std::size_t w = 0; w < nw; ++w) {
    const double* b = &buf[w * kPerWall];
    walls_[w].force = Vec3(b[0], b[1], b[2]);
    walls_[w].normal_force = b[3];
    walls_[w].stiffness_sum = b[4];
    walls_[w].contacts = std::lround(b[5]);
    walls_[w].moment = Vec3(b[6], b[7], b[8]);
  }
}

void Engine::step() {
  if (!initialized_) throw std::logic_error("Engine::step before initialize");
  run_hooks(HookPoint::kBeforeStep);
  timers_.next(Phase::kIntegrate);
  move();
  run_hooks(HookPoint::kAfterMove);
  timers_.next(Phase::kComm);
  if (needs_rebuild())
    rebuild();
  else
    halo_plan_.forward(p_, comm_);
  if (coupling_check_pending_) check_thermal_coupling();  // couple_every changed since the last check
  timers_.next(Phase::kContact);
  const double pipe_inv_eta = conduction_.begin(*this);
  compute_forces(pipe_inv_eta);
  conduction_.fuse(*this);
  timers_.next(Phase::kComm);
  halo_plan_.reverse(p_, comm_);  // ghosts' forces (and heat) to their owners
  reduce_wall_loads();
  conduction_.finish(*this);
  run_hooks(HookPoint::kAfterForces);
  timers_.next(Phase::kIntegrate);
  update_velocities(p_, s_.motion, st_.dt);
  st_.time += st_.dt;
  ++st_.step;
  timers_.next(Phase::kOther);
  run_hooks(HookPoint::kAfterStep);
}

void Engine::move() {
  max_disp2_ = update_positions(p_, st_.dt);
  for (Wall& w : walls_) w.move(st_.dt);
}

bool Engine::needs_rebuild() {
  // Walls are replicated, so their travel is the same on every rank; a wall and a
  // particle approaching each other share the skin, hence the sum. Thermal radius growth
  // closes gaps like a displacement (radius_growth_ is global).
  double wall_travel = 0.0;
  for (const Wall& w : walls_) wall_travel = std::max(wall_travel, w.moved_since_build);
  const bool need = comm_.any(rebuild_requested_ ||
                              std::sqrt(max_disp2_) + wall_travel + radius_growth_ > 0.5 * s_.skin);
  if (need && comm_.max(max_disp2_) > s_.skin * s_.skin) note_dangerous_rebuild();
  return need;
}

void Engine::note_dangerous_rebuild() {
  ++st_.counters.dangerous;
  recent_dangerous_.push_back(st_.step);
  while (recent_dangerous_.front() <= st_.step - kDangerousWindow) recent_dangerous_.pop_front();
  const long n = static_cast<long>(recent_dangerous_.size());
  if (warned_dangerous_ || n < kDangerousWarnCount) return;
  warned_dangerous_ = true;
  warn_(
      fmt::format("dangerous neighbour-list rebuilds recur: {} of the last {} steps (to step {}) rebuilt after a "
                  "ball had moved more than the skin ({:.3g} m) since the previous build, so contacts may have "
                  "been missed; balls are flying apart (a packing that does not fit its walls, too large a "
                  "timestep or loading rate). Warned once; the timing table gives the total",
                  n, kDangerousWindow, st_.step + 1, s_.skin));
}

void Engine::compute_forces(double pipe_inv_eta) {
  clear_forces(p_);
  const std::size_t nb0 = breaks_.size();
  tally_ = compute_pair_forces(p_, pairs_, s_.contact, s_.bond_law, st_.dt, breaks_, &s_.thermal_law, pipe_inv_eta);
  for (std::size_t k = nb0; k < breaks_.size(); ++k) {
    breaks_[k].time = st_.time + st_.dt;
    (breaks_[k].mode == BondStatus::kTension ? st_.broken_tension : st_.broken_shear) += 1;
  }
  const Phase caller = timers_.current();
  timers_.next(Phase::kWalls);
  compute_wall_forces(p_, wpairs_, walls_, s_.contact, st_.dt, loads_);
  timers_.next(caller);
}

void Engine::run(long steps, const std::function<void(long)>& after_step) {
  for (long k = 0; k < steps; ++k) {
    step();
    if (after_step) after_step(st_.step);
  }
}

long Engine::intact_bonds() const {
  long n = 0;
  for (std::int32_t b : pairs_.bond) n += (b >= 0);
  return n;
}

void Engine::update_timestep() {
  if (s_.dt > 0.0) {
    st_.dt = s_.dt;
    return;
  }
  // Dashpots lower the stability limit by sqrt(1 + beta^2) - beta (physics.md §4.4).
  const auto f = [](double b) { return std::sqrt(1.0 + b * b) - b; };
  const double dashpot = std::min(f(s_.contact.beta_n), f(s_.contact.beta_s));
  const double crit = dashpot * critical_timestep_now();
  st_.dt = std::isfinite(crit) ? std::min(s_.dt_safety * crit, s_.dt_max) : s_.dt_max;
}

double Engine::critical_timestep_now() {
  StiffnessSums k = stiffness_sums(p_, pairs_, wpairs_);
  halo_plan_.reverse_sum({&k.tran, &k.rot}, comm_);  // the ghosts' shares to their owners
  return comm_.min(rockdem::critical_timestep(p_, k));
}

double Engine::critical_timestep() {
  ensure_lists();
  return critical_timestep_now();
}

void Engine::set_bond_law(const BondParams& params) {
  s_.bond_law.mcf = params.effective_mcf();
  s_.bond_law.tan_phi = params.tan_phi();
}

long Engine::install_bonds(const BondParams& params) {
  // The material-wide part of the bond law comes with the bonds it governs.
  set_bond_law(params);
  // Only listed pairs can be bonded, and a pair is listed when its gap at the last build was
  // below the skin: make the lists hold every pair within the install gap.
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i) rmax = std::max(rmax, p_.r[i]);
  const double reach = install_reach(params, comm_.max(rmax));
  const bool widen = reach > s_.skin;
  // Wider for good, by the skin's own margin: a bond is computed whatever its gap, but its
  // partner must stay inside the halo (2 r_max + skin) of the owner at every later rebuild.
  if (widen) s_.skin += reach;
  // Since the build both ends of a pair may have moved (and grown) towards each other: a
  // pair now within `reach` had a gap below reach + moved then.
  const double moved = 2.0 * (std::sqrt(comm_.max(max_disp2_)) + radius_growth_);
  if (comm_.any(widen || !lists_valid_ || rebuild_requested_ || (moved > 0.0 && reach + moved >= s_.skin))) rebuild();
  const long added = rockdem::install_bonds(p_, pairs_, params);
  update_timestep();  // bonds stiffen the contacts: the stable step shrinks at once
  return comm_.sum(added);
}

ContactHistory Engine::current_history() const {
  ContactHistory h;
  if (lists_valid_)
    extract_history(p_, pairs_, wpairs_, h);
  else
    h = hist_;
  return h;
}

void Engine::restore(ContactHistory history, const EngineState& state, const std::vector<int>* owner_map) {
  p_.clear_ghosts();
  hist_ = std::move(history);
  if (hist_.offset.size() != p_.n_owned + 1) throw std::runtime_error("restore: history does not match particles");
  double rmax = 0.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i) rmax = std::max(rmax, p_.r[i]);
  rmax = std::max(comm_.max(rmax), s_.radius_hint);
  halo_ = 2.0 * rmax + s_.skin;
  decomp_.setup(s_.domain, halo_, comm_);
  const long before = comm_.sum(static_cast<long>(p_.n_owned));
  migrate(p_, hist_, decomp_, comm_);
  if (owner_map && decomp_.set_owner_map(*owner_map, comm_)) {
    migrate(p_, hist_, decomp_, comm_);
  } else {
    repartition();
  }
  const long after = comm_.sum(static_cast<long>(p_.n_owned));
  if (before != after)
    throw std::runtime_error(fmt::format("particle count changed in restore: {} -> {}", before, after));
  st_ = state;  // after the distribution, which counts its migrations and repartitions
  initialized_ = true;
  lists_valid_ = false;
  rebuild_requested_ = true;
}

GlobalStats Engine::stats() const {
  double ke = 0.0, vol = 0.0;
  for (std::size_t i = 0; i < p_.n_owned; ++i) {
    ke += 0.5 * p_.m[i] * p_.v[i].squaredNorm() + 0.5 * p_.inertia[i] * p_.w[i].squaredNorm();
    vol += 4.0 / 3.0 * std::numbers::pi * std::pow(p_.r[i], 3);
  }
  long wall_contacts = 0;
  for (const WallLoad& L : loads_) wall_contacts += L.contacts;
  const ContactForceSum cf = contact_force_sum(pairs_);
  std::vector<double> buf = {static_cast<double>(p_.n_owned),
                             static_cast<double>(cf.touching),
                             static_cast<double>(wall_contacts),
                             cf.sum,
                             unbalanced_force_sum(p_, s_.motion.gravity),
                             ke,
                             vol,
                             static_cast<double>(p_.n_ghost()),
                             static_cast<double>(intact_bonds()),
                             static_cast<double>(st_.broken_tension),
                             static_cast<double>(st_.broken_shear),
                             static_cast<double>(cf.count)};
  comm_.sum_in_place(buf);
  GlobalStats g;
  g.particles = std::lround(buf[0]);
  g.contacts = std::lround(buf[1]);
  g.wall_contacts = std::lround(buf[2]);
  g.contact_force_sum = buf[3];
  g.unbalanced_sum = buf[4];
  g.kinetic = buf[5];
  g.ball_volume = buf[6];
  g.ghosts = std::lround(buf[7]);
  g.bonds = std::lround(buf[8]);
  g.broken_tension = std::lround(buf[9]);
  g.broken_shear = std::lround(buf[10]);
  g.force_contacts = std::lround(buf[11]);
  return g;
}

}  // namespace rockdem

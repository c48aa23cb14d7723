// The Engine's step hooks (parallel/step_hooks.hpp), its restorable state (EngineState) and
// the phase timers that the timing table adds up.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "parallel/engine.hpp"
#include "parallel/timing_report.hpp"
#include "test_helpers.hpp"

using namespace rockdem;

namespace {

// One free ball moving at constant velocity (no gravity, no contacts) and one plane wall
// moving towards it, far away.
std::unique_ptr<Engine> free_ball() {
  EngineSettings s;
  s.contact.use_emod = false;
  s.contact.kn = 1e6;
  s.contact.ks = 1e6;
  s.motion.gravity = Vec3::Zero();
  s.dt = 1e-6;
  s.domain.lo = Vec3(-0.01, -0.01, -0.01);
  s.domain.hi = Vec3(0.01, 0.01, 0.01);
  auto e = std::make_unique<Engine>(Comm::world(), s);
  e->walls().push_back(Wall::make("floor", PlaneWall{Vec3(0, 0, -0.009), Vec3::UnitZ(), Vec3(0, 0, 0.01)}, 0.0));
  const std::size_t i = e->particles().add_owned(0, Vec3::Zero(), 1e-3, 2650.0);
  e->particles().v[i] = Vec3(1.0, 0.0, 0.0);
  e->initialize();
  return e;
}

}  // namespace

TEST_CASE("step hooks run once per step at their points, in order, and can be removed", "[hooks]") {
  auto e = free_ball();
  std::vector<std::string> calls;
  auto log = [&](const char* what) {
    return [&calls, what](Engine& en) { calls.push_back(what + std::to_string(en.step_index())); };
  };
  e->add_hook(HookPoint::kAfterStep, "after_step", log("after_step@"));
  e->add_hook(HookPoint::kBeforeStep, "before", log("before@"));
  const HookId forces = e->add_hook(HookPoint::kAfterForces, "forces", log("forces@"));
  e->add_hook(HookPoint::kAfterMove, "move", log("move@"));
  e->add_hook(HookPoint::kBeforeStep, "before too", log("before2@"));
  e->step();
  // time() and step_index() advance at the end of the step.
  CHECK(calls == std::vector<std::string>{"before@0", "before2@0", "move@0", "forces@0", "after_step@1"});
  calls.clear();
  CHECK(e->remove_hook(forces));
  CHECK_FALSE(e->remove_hook(forces));
  e->step();
  CHECK(calls == std::vector<std::string>{"before@1", "before2@1", "move@1", "after_step@2"});
  CHECK(e->timers().shares().count("forces") == 1);  // its time is kept after removal
}

TEST_CASE("after_move sees the moved positions and walls, after_forces the summed wall loads", "[hooks]") {
  auto e = free_ball();
  const double dt = e->dt();
  double x_seen = -1.0, wall_seen = -1.0;
  e->add_hook(HookPoint::kAfterMove, "probe", [&](Engine& en) {
    x_seen = en.particles().x[0].x();
    wall_seen = std::get<PlaneWall>(en.walls()[0].shape).point.z();
  });
  long contacts_seen = -1;
  e->add_hook(HookPoint::kAfterForces, "loads", [&](Engine& en) { contacts_seen = en.walls()[0].contacts; });
  e->step();
  CHECK(x_seen == 1.0 * dt);
  CHECK(wall_seen == Approx(-0.009 + 0.01 * dt).epsilon(1e-12));
  CHECK(contacts_seen == 0);
}

TEST_CASE("a hook that sets a wall velocity steers the next move; ScopedHook removes itself", "[hooks]") {
  auto e = free_ball();
  const double dt = e->dt();
  {
    const ScopedHook stop(*e, HookPoint::kAfterForces, "stop the floor",
                          [](Engine& en) { std::get<PlaneWall>(en.walls()[0].shape).velocity = Vec3::Zero(); });
    e->step();  // moves at 0.01 m/s, then the hook stops the wall
    e->step();
  }
  const double z = std::get<PlaneWall>(e->walls()[0].shape).point.z();
  CHECK(z == Approx(-0.009 + 0.01 * dt).epsilon(1e-12));
  std::get<PlaneWall>(e->walls()[0].shape).velocity = Vec3(0, 0, 0.01);
  e->step();  // the hook is gone: the wall moves again
  CHECK(std::get<PlaneWall>(e->walls()[0].shape).point.z() == Approx(z + 0.01 * dt).epsilon(1e-12));
}

TEST_CASE("hooks may remove themselves but not add hooks while running", "[hooks]") {
  auto e = free_ball();
  int calls = 0;
  HookId self;
  self = e->add_hook(HookPoint::kBeforeStep, "once", [&](Engine& en) {
    ++calls;
    en.remove_hook(self);
  });
  e->step();
  e->step();
  CHECK(calls == 1);
  e->add_hook(HookPoint::kAfterStep, "adder",
              [](Engine& en) { en.add_hook(HookPoint::kAfterStep, "x", [](Engine&) {}); });
  CHECK_THROWS_AS(e->step(), std::logic_error);
}

TEST_CASE("the phases, Control included, add up to the wall time", "[hooks][timers]") {
  auto e = free_ball();
  e->timers().reset();
  e->add_hook(HookPoint::kAfterForces, "sleepy",
              [](Engine&) { std::this_thread::sleep_for(std::chrono::milliseconds(2)); });
  e->run(5);
  {
    const ScopedPhase output(e->timers(), Phase::kOutput);
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  CHECK(e->timers().current() == Phase::kOther);
  const auto s = e->timers().until_now();
  double sum = 0.0;
  for (double v : s) sum += v;
  const double elapsed = e->timers().elapsed();
  CHECK(sum <= elapsed);
  CHECK(sum == Approx(elapsed).epsilon(1e-3));
  CHECK(s[static_cast<int>(Phase::kControl)] >= 0.010);
  CHECK(s[static_cast<int>(Phase::kOutput)] >= 0.003);
  CHECK(e->timers().shares().at("sleepy") >= 0.010);
  const std::string table = timing_report(*e, 5);
  CHECK(table.find("Control") != std::string::npos);
  CHECK(table.find("  sleepy") != std::string::npos);
  CHECK(table.find("Total") != std::string::npos);
  e->timers().reset();  // the shares restart with the phases
  CHECK(e->timers().shares().at("sleepy") == 0.0);
}

TEST_CASE("EngineState: restore puts back the clock, counters, broken totals and thermal clock", "[state]") {
  auto a = free_ball();
  a->run(7);
  a->thermal_step(1e-3);
  const EngineState s = a->state();
  CHECK(s.step == 7);
  CHECK(s.time == Approx(7e-6));
  CHECK(s.thermal_steps == 1);
  EngineState changed = s;
  changed.broken_tension = 3;
  changed.broken_shear = 4;
  auto b = free_ball();
  b->restore(a->current_history(), changed, nullptr);
  const EngineState r = b->state();
  CHECK(r.time == s.time);
  CHECK(r.step == s.step);
  CHECK(r.dt == s.dt);
  CHECK(r.counters.rebuilds == s.counters.rebuilds);
  CHECK(r.thermal_time == s.thermal_time);
  CHECK(r.thermal_steps == 1);
  CHECK(b->stats().broken_tension == 3);
  CHECK(b->stats().broken_shear == 4);
}

TEST_CASE("settings change only through the named setters", "[state]") {
  EngineSettings s;
  Engine e(Comm::world(), s);
  e.set_domain(Box{Vec3(-1, -1, -1), Vec3(1, 1, 1)});
  CHECK(e.settings().domain.hi.x() == 1.0);
  e.particles().add_owned(0, Vec3::Zero(), 1e-3, 2650.0);
  e.initialize();
  CHECK_THROWS_AS(e.set_domain(Box{}), std::logic_error);
  e.set_skin(2e-4);
  CHECK(e.settings().skin == 2e-4);
  const long builds = e.counters().rebuilds;
  e.step();  // set_skin forces a rebuild
  CHECK(e.counters().rebuilds == builds + 1);
}

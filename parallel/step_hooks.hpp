#pragma once
// Named points of Engine::step where scenarios attach per-step controllers (wall servos,
// prescribed tool motion, load ramps) instead of steering between steps.
//
// A hook is called once per step at its point, never per particle; a point without hooks
// costs one test of an empty vector. Hooks run in the order they were added, on every rank
// (register them the same way on every rank: a hook may use collectives). Their time is
// charged to Phase::kControl and, per name, to a share of it (PhaseTimers::share) that the
// timing table lists.
#include <array>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/timers.hpp"

namespace rockdem {

class Engine;

enum class HookPoint : int {
  // Before anything moves. The previous step's state is complete (positions, velocities,
  // forces, wall loads).
  kBeforeStep,
  // Owned positions and walls have moved by v dt; ghosts and lists are not updated yet. The
  // rebuild decision follows, so a request_rebuild() made here (after changing radii, say)
  // takes effect in this step.
  kAfterMove,
  // Forces, torques and heat are summed onto the owners and the wall loads (force, normal
  // force, contacts, stiffness sum) over ranks; velocities are not updated yet and time() is
  // still the step's start. Servos read the wall loads here; the wall velocities they set
  // apply from the next step's move.
  kAfterForces,
  // The step is complete: velocities updated, time() and step_index() advanced.
  kAfterStep,
  kCount
};

inline constexpr std::array<std::string_view, static_cast<int>(HookPoint::kCount)> kHookPointNames{
    "before_step", "after_move", "after_forces", "after_step"};

using StepHook = std::function<void(Engine&)>;

// Names a registered hook for Engine::remove_hook.
struct HookId {
  long value = -1;
};

class StepHooks {
 public:
  // Not from inside a hook (throws std::logic_error). `timers` keep the hook's share.
  HookId add(HookPoint at, std::string name, StepHook fn, PhaseTimers& timers);
  // From inside a hook too: the hook is skipped from then on and erased when the run of
  // hooks ends. False if `id` names no registered hook.
  bool remove(HookId id);
  bool empty(HookPoint at) const { return lists_[static_cast<int>(at)].empty(); }
  // Calls the hooks of `at`, charging Phase::kControl; resumes the running phase after.
  void run(HookPoint at, Engine& e, PhaseTimers& timers);

 private:
  struct Entry {
    long id;
    std::string name;
    StepHook fn;
    double* seconds;  // the hook's share of Control in the engine's timers
    bool removed = false;
  };
  void erase_removed();
  std::array<std::vector<Entry>, static_cast<int>(HookPoint::kCount)> lists_;
  long next_id_ = 0;
  bool running_ = false;
  bool pending_erase_ = false;
};

}  // namespace rockdem

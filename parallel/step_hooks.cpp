#include "parallel/step_hooks.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace rockdem {

HookId StepHooks::add(HookPoint at, std::string name, StepHook fn, PhaseTimers& timers) {
  // A hook added to the list being run could move the entries under the running one.
  if (running_) throw std::logic_error("StepHooks::add from inside a hook");
  if (!fn) throw std::invalid_argument("StepHooks::add: empty hook '" + name + "'");
  double* seconds = timers.share(name);
  const long id = next_id_++;
  lists_[static_cast<int>(at)].push_back(Entry{id, std::move(name), std::move(fn), seconds});
  return HookId{id};
}

bool StepHooks::remove(HookId id) {
  for (auto& list : lists_)
    for (Entry& h : list)
      if (h.id == id.value && !h.removed) {
        // Marked, not erased: the hook may be the one running (it removes itself).
        h.removed = true;
        pending_erase_ = true;
        if (!running_) erase_removed();
        return true;
      }
  return false;
}

void StepHooks::erase_removed() {
  if (!std::exchange(pending_erase_, false)) return;
  for (auto& list : lists_) std::erase_if(list, [](const Entry& h) { return h.removed; });
}

void StepHooks::run(HookPoint at, Engine& e, PhaseTimers& timers) {
  // Restores the running phase and erases hooks removed meanwhile, also when a hook throws.
  struct Guard {
    StepHooks& hooks;
    PhaseTimers& timers;
    Phase resume;
    ~Guard() {
      hooks.running_ = false;
      hooks.erase_removed();
      timers.next(resume);
    }
  } guard{*this, timers, timers.current()};
  timers.next(Phase::kControl);
  running_ = true;
  auto t0 = PhaseTimers::Clock::now();
  for (Entry& h : lists_[static_cast<int>(at)]) {
    if (h.removed) continue;
    h.fn(e);
    const auto t1 = PhaseTimers::Clock::now();
    *h.seconds += std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  }
}

}  // namespace rockdem

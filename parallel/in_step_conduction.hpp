#pragma once
// Conduction inside the mechanical step (thermal.couple_every = N, physics.md §8): every N-th
// step is also one conduction step of N dt that adds no message of its own.
//
//   begin   before the contact loop: zero the heat of owned and ghost particles; the loop
//           adds the ball-ball pipe powers with the conductance factor begin() returns
//   fuse    after the loop: the ball-wall pipes, the walls' heat flows (summed over ranks
//           when a wall is hot)
//   (the step's force reverse carries the ghosts' heat to their owners)
//   finish  after that reverse: T += N dt Q / (m c_v), the thermal clock, and the thermal
//           strains when thermal.couple_expansion
//
// On the other steps the three calls return at once. The result is that of
// Engine::thermal_step(N dt) at the same state, bit for bit (tests/unit/test_heat_conduction).
namespace rockdem {

class Engine;

class InStepConduction {
 public:
  // Returns the pipe conductance factor 1/eta for compute_pair_forces, 0 when this step
  // does not conduct.
  double begin(Engine& e);
  void fuse(Engine& e);
  void finish(Engine& e);

 private:
  bool active_ = false;
  double dt_th_ = 0.0;  // N dt [s]
};

}  // namespace rockdem

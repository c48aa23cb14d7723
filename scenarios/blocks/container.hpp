#pragma once
// Specimen containers built from rigid walls: the paper's cylinder (bottom platen at
// z = 0, top platen at z = H, lateral cylinder of radius R about the z axis) and a
// rectangular box (six planes, for the reference benchmarks). A container measures
// its wall stresses and porosity and drives its walls by servo control.
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/servo.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/engine_config.hpp"

namespace rockdem {

struct ContainerState {
  double volume = 0;
  double sigma_lateral = 0;  // mean stress on the lateral walls, compression positive [Pa]
  double sigma_top = 0, sigma_bottom = 0;
  double porosity = 0;
  double height = 0, width = 0;  // platen separation; diameter (cylinder) or mean side (box)
  double mean_stress() const { return (2.0 * sigma_lateral + sigma_top + sigma_bottom) / 4.0; }
  double max_abs_stress() const {
    return std::max({std::abs(sigma_lateral), std::abs(sigma_top), std::abs(sigma_bottom)});
  }
};

class Container {
 public:
  enum class Shape { kCylinder, kBox };
  // Cylinder: size = {diameter, diameter, height}; box: size = {Lx, Ly, Lz}, lower corner at
  // (-Lx/2, -Ly/2, 0). Adds the walls to the engine.
  Container(Engine& e, Shape shape, const Vec3& size, double wall_fric);

  Shape shape() const { return shape_; }
  Box bounding_box(double margin) const;
  // Uses the wall loads summed over ranks in the last step.
  ContainerState measure(const Engine& e, double ball_volume) const;
  // Lateral and axial walls servoed towards their targets.
  void servo(Engine& e, const ContainerState& s, const ServoParams& lateral, const ServoParams& axial) const;
  // Only the lateral walls (platens keep their velocities): triaxial confinement.
  void servo_lateral(Engine& e, const ContainerState& s, const ServoParams& lateral) const;
  // The same as per-step controllers for HookPoint::kAfterForces (the wall loads of the
  // step just computed; the velocities apply from the next step's move). They refer to
  // this container, which must outlive them.
  StepHook servo_hook(const ServoParams& lateral, const ServoParams& axial) const;
  StepHook lateral_servo_hook(const ServoParams& lateral) const;
  void stop(Engine& e) const;
  // Move the lateral walls out of reach (UCS: no confinement).
  void remove_lateral(Engine& e) const;
  int top() const { return top_; }
  int bottom() const { return bottom_; }
  const std::vector<int>& lateral() const { return lateral_; }

  // Fill with particles on a jittered cubic lattice: N = (1 - porosity) V / E[V_ball] sites
  // chosen at random (the N smallest site hashes), radii drawn by gid and scaled down so no two
  // overlap. In parallel from the start: each rank enumerates an equal share of the sites
  // (scenarios/blocks/genesis_lattice.hpp) and adds the particles of its own, so no rank holds
  // the whole model; the same particles on any rank count. Engine::initialize moves them.
  // Returns the radius scale used (radius = true radius * scale).
  double generate(Engine& e, const ParticleSpec& spec, double porosity, std::uint64_t seed) const;

 private:
  bool inside(const Vec3& x, double margin) const;
  Shape shape_;
  Vec3 size_;
  int top_ = -1, bottom_ = -1;
  std::vector<int> lateral_;
};

}  // namespace rockdem

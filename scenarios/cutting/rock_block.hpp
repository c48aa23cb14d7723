#pragma once
// The rock block a linear cut runs over (physics.md §10.5): a bonded specimen packed in a box
// container, its top wall taken out of reach (the free surface the cutters roll on), the
// bottom wall fixed and the four lateral walls held at the confining pressure by servo
// control, or fixed where the confinement is zero.
#include "core/servo.hpp"
#include "parallel/engine.hpp"
#include "scenarios/blocks/container.hpp"

namespace rockdem {

class RockBlock {
 public:
  // `box` must be a Container::Shape::kBox container of `e` that outlives the block.
  RockBlock(Engine& e, const Container& box);

  // Holds the balls touching the bottom wall still (velocity and spin zero): the rough, rigid
  // base the block stands on. On the smooth wall alone the block has a rigid-body mode, and
  // once the top is open the base contacts' locked-in stress lifts it. Returns how many
  // balls were fixed. Collective.
  long fix_base_layer();
  // Moves the top wall far above the block (its index stays, so the walls after it keep theirs).
  void open_top();
  // The height of the free surface [m]: the median over columns of the block (squares of four
  // largest radii across) of the highest ball top in each, so a loose ball lying on the
  // surface does not lift it. Collective.
  double surface_height() const;
  // The extent of the block between its lateral walls (x: along the track, y: across) [m].
  double length() const;
  double width() const;
  double entry_x() const;  // the entry face, where the cut starts (the x-low wall)
  double y_low() const;    // the y-low side wall (the block spans y_low + [0, width])
  // Mean compressive stress on the lateral walls over the faces up to `height` [Pa].
  double lateral_stress(double height) const;
  // A controller for HookPoint::kAfterForces: the lateral walls servoed to sp.target over
  // their faces of height `height` (the block's surface height); the end faces (entry and far,
  // across the track) only while they are not held. Refers to this block.
  StepHook confinement_hook(const ServoParams& sp, double height) const;
  // Holds the entry and far walls where they are. The cut's rolling force pushes the block along
  // the track; a wall at constant stress gives way to it, and the block ahead of the cutters
  // slides with it over the bottom (in the disc, the rock ahead holds it back).
  void hold_end_faces();
  bool end_faces_held() const { return end_faces_held_; }

 private:
  Engine& e_;
  const Container& box_;
  bool end_faces_held_ = false;
  const PlaneWall& plane(int k) const;  // lateral wall k: xlo, xhi, ylo, yhi
  double face_area(int k, double height) const;
};

}  // namespace rockdem

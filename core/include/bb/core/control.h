// What a closed-loop task tells a policy at step t besides the belief. Plain data in core, so
// that envs/ (the tasks, which fill it) and policies/ (which read it) never include each other;
// suites/ hands one to the other.
#pragma once

#include <vector>

#include "bb/core/linalg.h"

namespace bb {

// A closed disk in the plane of the position coordinates (safe-nav's hazards).
struct Disk {
  Vec center;  // 2 entries
  double radius = 0;
};

// The actions a task accepts and how an action becomes the input u_t that acts on the state (and
// that the estimators are told, so their model stays exact).
struct ActionSpace {
  enum class Kind {
    kBox,       // u_i = clamp(a_i, -half_widths_i, half_widths_i)
    kNormBall,  // u = a min(1, radius / |a|) (Mountain Hike's clipnorm)
  };
  Kind kind = Kind::kBox;
  Vec half_widths;    // kBox: one per action component
  double radius = 0;  // kNormBall
  int dim = 0;        // the number of action components (= the model's input dimension)

  // u = the clipped action. a and u have dim entries; allocation-free; a non-finite a gives a
  // non-finite u (callers check). u may alias a.
  void Apply(const VecRef& a, Eigen::Ref<Vec> u) const;
};

// Where the planar position and velocity sit in the state, for the scripted controllers and the
// shield.
struct PlanarLayout {
  int position = 0;   // x(position), x(position + 1): the position in the plane
  int velocity = -1;  // x(velocity), x(velocity + 1): the velocity; -1 when the task is kinematic
                      // (the input moves the position directly, as in Mountain Hike)
  double dt = 1;      // the time step of the dynamics
  // Where the position and the velocity sit in the raw observation, for a policy that runs
  // without an estimator (it steers from the observed values): y(observed_position),
  // y(observed_position + 1), and likewise the velocity; -1 when the observation does not hold
  // them directly.
  int observed_position = -1;
  int observed_velocity = -1;
};

// The per-step context. A task's episode owns it and updates it in place (the target moves when
// safe-nav draws a new goal), so handing it to a policy allocates nothing.
struct ControlContext {
  PlanarLayout layout;
  ActionSpace actions;
  Vec target;                 // the default target of a goal-seeking policy (2 entries)
  std::vector<Disk> hazards;  // empty when the task has none
  Vec arena_low, arena_high;  // the map's corners (2 entries each)
};

}  // namespace bb

// Small hand-made planar models and contexts for the policy tests: a 2-D kinematic point
// (Mountain Hike's form: x+ = x + u + w) and a 4-D double integrator (safe-nav's form: state
// [px, py, vx, vy], input an acceleration box).
#pragma once

#include "bb/core/control.h"
#include "bb/core/linear_model.h"
#include "bb/core/noise_bound.h"

namespace bb::testing {

// x+ = x + u + w, y = x + v, |w_i| <= q, |v_i| <= r.
inline LinearModel KinematicModel(double q, double r) {
  LinearModel m;
  m.A = Mat::Identity(2, 2);
  m.B = Mat::Identity(2, 2);
  m.C = Mat::Identity(2, 2);
  m.process_noise = NoiseBound::MakeBox(Vec::Constant(2, q));
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, r));
  m.initial_set = Ellipsoid::Ball(Vec::Zero(2), 0.1);
  return m;
}

// p+ = p + dt v + dt^2 / 2 u, v+ = v + dt u (+ w), y = x + v.
inline LinearModel DoubleIntegratorModel(double dt, const Vec& process_half_widths, double r) {
  LinearModel m;
  m.A = Mat::Identity(4, 4);
  m.A.topRightCorner(2, 2) = dt * Mat::Identity(2, 2);
  m.B = Mat::Zero(4, 2);
  m.B.topRows(2) = 0.5 * dt * dt * Mat::Identity(2, 2);
  m.B.bottomRows(2) = dt * Mat::Identity(2, 2);
  m.C = Mat::Identity(4, 4);
  m.process_noise = NoiseBound::MakeBox(process_half_widths);
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(4, r));
  m.initial_set = Ellipsoid::Ball(Vec::Zero(4), 0.1);
  return m;
}

inline ControlContext KinematicContext(double radius) {
  ControlContext c;
  c.layout.position = 0;
  c.layout.velocity = -1;
  c.layout.dt = 1;
  c.layout.observed_position = 0;
  c.actions.kind = ActionSpace::Kind::kNormBall;
  c.actions.radius = radius;
  c.actions.dim = 2;
  c.target = Vec::Zero(2);
  c.arena_low = Vec::Constant(2, -10);
  c.arena_high = Vec::Constant(2, 10);
  return c;
}

inline ControlContext DoubleIntegratorContext(double dt, double accel) {
  ControlContext c;
  c.layout.position = 0;
  c.layout.velocity = 2;
  c.layout.dt = dt;
  c.layout.observed_position = 0;
  c.layout.observed_velocity = 2;
  c.actions.kind = ActionSpace::Kind::kBox;
  c.actions.half_widths = Vec::Constant(2, accel);
  c.actions.dim = 2;
  c.target = Vec::Zero(2);
  c.arena_low = Vec::Constant(2, -1.5);
  c.arena_high = Vec::Constant(2, 1.5);
  return c;
}

}  // namespace bb::testing

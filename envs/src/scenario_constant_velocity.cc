// constant-velocity: a point in the plane with state [px, py, vx, vy], position measured.
#include <numbers>

#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const double dt = params.GetDouble("dt");
  const double accel = params.GetDouble("accel_bound");
  const double obs = params.GetDouble("obs_half_width");
  const double rp = params.GetDouble("initial_position_radius");
  const double rv = params.GetDouble("initial_velocity_radius");

  LinearModel model;
  model.A = Mat::Identity(4, 4);
  model.B = Mat::Zero(4, 2);  // u is a known acceleration held over the step
  model.C = Mat::Zero(2, 4);
  for (int i = 0; i < 2; ++i) {
    model.A(i, i + 2) = dt;
    model.B(i, i) = dt * dt / 2;
    model.B(i + 2, i) = dt;
    model.C(i, i) = 1;
  }
  // An unknown acceleration a with |a_i| <= accel held over the step moves the position by
  // a dt^2 / 2 and the velocity by a dt; the box below contains that effect.
  Vec q(4);
  q << accel * dt * dt / 2, accel * dt * dt / 2, accel * dt, accel * dt;
  model.process_noise = NoiseBound::MakeBox(q);
  model.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, obs));
  Vec p0(4);
  p0 << rp * rp, rp * rp, rv * rv, rv * rv;
  model.initial_set = Ellipsoid(Vec::Zero(4), p0.asDiagonal());
  // u = amplitude [cos, sin](2 pi t / period): a circular manoeuvre.
  return std::make_unique<SinusoidInputScenario>(
      std::move(model), params.GetDouble("input_amplitude"), params.GetDouble("input_period"),
      std::vector<double>{std::numbers::pi / 2, 0.0});
}

}  // namespace

ScenarioDef ConstantVelocityScenario() {
  return {{"constant-velocity",
           "2-D constant velocity, x = [px, py, vx, vy], y = position; box noise from a bounded "
           "acceleration; u = amplitude [cos, sin](2 pi t / period), an acceleration",
           {
               ParamSpec::Double("dt", 0.1, 1e-6, 1e3, "time step"),
               ParamSpec::Double("accel_bound", 0.5, 0, 1e6,
                                 "bound on the unknown acceleration per axis (process noise box "
                                 "a dt^2/2 on position, a dt on velocity)"),
               ParamSpec::Double("obs_half_width", 0.1, 0, 1e6,
                                 "half-width of the position measurement error box"),
               ParamSpec::Double("initial_position_radius", 1.0, 0, 1e6,
                                 "initial set semi-axis along each position axis (centre 0)"),
               ParamSpec::Double("initial_velocity_radius", 0.5, 0, 1e6,
                                 "initial set semi-axis along each velocity axis (centre 0)"),
               ParamSpec::Double("input_amplitude", 0.5, 0, 1e6,
                                 "amplitude of the known acceleration input (0: no input)"),
               ParamSpec::Double("input_period", 50, 1e-3, 1e9, "period of the input, in steps"),
           }},
          &Make};
}

}  // namespace bb::envs_internal

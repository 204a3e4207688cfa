// van-der-pol: the Van der Pol oscillator x0'' = mu (1 - x0^2) x0' - x0 + u, x = [position,
// velocity], discretised by explicit Euler, position measured. Hessian bounds analytic.
#include <cmath>
#include <memory>

#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "bb/core/smooth_map.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

// f(x, u) = [x0 + dt x1, x1 + dt (mu (1 - x0^2) x1 - x0 + u)]. f_0 is linear; f_1 has
// d^2 f_1 / dx0^2 = -2 dt mu x1, d^2 f_1 / dx0 dx1 = -2 dt mu x0, d^2 f_1 / dx1^2 = 0, so over the
// box |x - c| <= delta the exact entrywise maxima are 2 dt |mu| (|c1| + delta1) and
// 2 dt |mu| (|c0| + delta0).
class VanDerPolDynamics final : public SmoothMap {
 public:
  VanDerPolDynamics(double dt, double mu) : SmoothMap(2, 1, 2), dt_(dt), mu_(mu) {}

  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + dt_ * x(1);
    out(1) = x(1) + dt_ * (mu_ * (1 - x(0) * x(0)) * x(1) - x(0) + u(0));
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1;
    jac(0, 1) = dt_;
    jac(1, 0) = dt_ * (-2 * mu_ * x(0) * x(1) - 1);
    jac(1, 1) = 1 + dt_ * mu_ * (1 - x(0) * x(0));
  }
  void HessianBound(const VecRef& center, const VecRef& delta, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    // The factor (1 + kRounding) covers the rounding of these few products (a few ulps).
    const double scale = 2 * std::abs(dt_ * mu_) * (1 + kRounding);
    bound.setZero();
    bound(2, 0) = scale * (std::abs(center(1)) + std::abs(delta(1)));
    bound(2, 1) = scale * (std::abs(center(0)) + std::abs(delta(0)));
    bound(3, 0) = bound(2, 1);
  }

 private:
  static constexpr double kRounding = 1e-15;
  double dt_;
  double mu_;
};

NoiseBound Bound(const Vec& half_widths, bool box) {
  if (box) return NoiseBound::MakeBox(half_widths);
  return NoiseBound::MakeEllipsoid(Mat(half_widths.cwiseAbs2().asDiagonal()));
}

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const double dt = params.GetDouble("dt");
  const bool box = params.GetString("noise_shape") == "box";
  Vec c0(2);
  c0 << params.GetDouble("initial_position"), params.GetDouble("initial_velocity");
  const double r0 = params.GetDouble("initial_radius");

  SystemModel model;
  model.dynamics = std::make_shared<VanDerPolDynamics>(dt, params.GetDouble("mu"));
  LinearModel& lin = model.linear;
  // The Jacobians at the nominal point (initial centre, u = 0): dimensions, not the model.
  lin.A.resize(2, 2);
  model.dynamics->Jacobian(c0, Vec::Zero(1), lin.A);
  lin.B = Mat::Zero(2, 1);
  lin.B(1, 0) = dt;
  lin.C = Mat::Zero(1, 2);
  lin.C(0, 0) = 1;
  Vec q(2);
  q << params.GetDouble("position_noise"), params.GetDouble("velocity_noise");
  lin.process_noise = Bound(q, box);
  lin.observation_noise = Bound(Vec::Constant(1, params.GetDouble("obs_bound")), box);
  lin.initial_set = Ellipsoid(c0, r0 * r0 * Mat::Identity(2, 2));
  return std::make_unique<SinusoidInputScenario>(
      std::move(model), params.GetDouble("input_amplitude"), params.GetDouble("input_period"),
      std::vector<double>{0.0});
}

}  // namespace

ScenarioDef VanDerPolScenario() {
  return {
      {"van-der-pol",
       "Van der Pol oscillator, x = [position, velocity], explicit Euler: x0+ = x0 + dt x1 + w0, "
       "x1+ = x1 + dt (mu (1 - x0^2) x1 - x0 + u) + w1; y = x0 + v; bounded w, v; "
       "u = amplitude sin(2 pi t / period)",
       // The state ranges stay near the limit cycle (amplitude about 2): the explicit Euler step
       // of the cubic term diverges within a few steps from states of magnitude about
       // (mu dt)^-1/2, 4.5 at the defaults (the 1e3 and 1e6 ends declared before did).
       {
           ParamSpec::Double("mu", 1.0, 0, 100, "nonlinearity (damping) parameter mu"),
           ParamSpec::Double("dt", 0.05, 1e-6, 1.0, "time step"),
           ParamSpec::Double("position_noise", 0.005, 0, 1,
                             "process noise half-width on the position (box; ellipsoid: the "
                             "inscribed semi-axis)"),
           ParamSpec::Double("velocity_noise", 0.02, 0, 1,
                             "process noise half-width on the velocity (as position_noise)"),
           ParamSpec::Double("obs_bound", 0.05, 0, 1e6,
                             "half-width of the position measurement error"),
           ParamSpec::Choice("noise_shape", "box", {"box", "ellipsoid"},
                             "kind of the process and observation bounds"),
           ParamSpec::Double("initial_position", 2.0, -4, 4, "centre of the initial set: position"),
           ParamSpec::Double("initial_velocity", 0.0, -4, 4, "centre of the initial set: velocity"),
           ParamSpec::Double("initial_radius", 0.2, 0, 1,
                             "initial set: the ball of this radius around the centre"),
           ParamSpec::Double("input_amplitude", 0.0, 0, 10,
                             "amplitude of the known forcing input (0: unforced)"),
           ParamSpec::Double("input_period", 100, 1e-3, 1e9, "period of the input, in steps"),
       }},
      &Make};
}

}  // namespace bb::envs_internal

// pendulum: a damped, torque-driven pendulum, x = [angle, rate], discretised by explicit Euler;
// the angle is measured directly (linear h) or through the horizontal position of the bob (or the
// whole bob position), which makes h nonlinear. Hessian bounds of sin and cos over an interval come
// from Boost.Interval (the sine and cosine over an interval).
#include <boost/numeric/interval.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "bb/core/smooth_map.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

namespace interval_lib = boost::numeric::interval_lib;
// Boost.Interval does the case analysis of sin and cos over an interval (monotone pieces, a peak
// or a trough inside, a whole period), here in round-to-nearest with no rounding-mode switches:
// the directed-rounding policies (save_state with rounded_transc_std) switch the FPU mode around
// every operation, which cost ~750 ns per pendulum step, more than the rest of the step. The
// rounding is covered instead by the outward widening kTrigSlack below.
using Interval = boost::numeric::interval<
    double,
    interval_lib::policies<interval_lib::save_state_nothing<interval_lib::rounded_transc_exact<
                               double, interval_lib::rounded_arith_exact<double>>>,
                           interval_lib::checking_base<double>>>;

// Outward widening of the enclosures of sin and cos, absolute, per unit of 1 + max(|lo|, |hi|).
// sin and cos are 1-Lipschitz, so an error e in an argument moves a value by at most e. The
// errors in round-to-nearest: lo, hi themselves (c +- delta, 1/2 ulp of |x|), the reduction
// x - n (2 pi) and the shift by pi/2 (a few ulps of |x| + 2 pi, Boost's pi enclosures included),
// and libm's cos (within 1 ulp of a value <= 1 in glibc): at most ~10 ulps of 1 + |x| for
// |x| >= 1 and ~10 ulps of 2 pi below. 64 ulps per unit of 1 + |x| (1.4e-14) cover that sum with
// a wide margin and stay far below any remainder that matters.
constexpr double kTrigSlack = 64 * std::numeric_limits<double>::epsilon();

// max |sin(x)| (or |cos(x)|) over |x - center| <= delta: a sound upper bound in [0, 1].
double MaxAbsTrig(double center, double delta, bool cosine) {
  const double lo = center - delta;
  const double hi = center + delta;
  // sin and cos never exceed 1 in magnitude, whatever the argument: a sound bound for an
  // unbounded or non-finite box (the remainder is then non-finite anyway).
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return 1.0;
  const Interval x(lo, hi);
  const Interval range = cosine ? boost::numeric::cos(x) : boost::numeric::sin(x);
  const double bound = std::max(std::abs(range.lower()), std::abs(range.upper())) +
                       kTrigSlack * (1 + std::max(std::abs(lo), std::abs(hi)));
  return std::min(1.0, bound);
}

// f(x, u) = [x0 + dt x1, x1 + dt (-(g/l) sin x0 - b x1 + u)]. The only curved entry is
// d^2 f_1 / dx0^2 = dt (g/l) sin x0.
class PendulumDynamics final : public SmoothMap {
 public:
  PendulumDynamics(double dt, double g_over_l, double damping)
      : SmoothMap(2, 1, 2), dt_(dt), g_over_l_(g_over_l), damping_(damping) {}

  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + dt_ * x(1);
    out(1) = x(1) + dt_ * (-g_over_l_ * std::sin(x(0)) - damping_ * x(1) + u(0));
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1;
    jac(0, 1) = dt_;
    jac(1, 0) = -dt_ * g_over_l_ * std::cos(x(0));
    jac(1, 1) = 1 - dt_ * damping_;
  }
  void HessianBound(const VecRef& center, const VecRef& delta, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
    bound(2, 0) = std::abs(dt_ * g_over_l_) * MaxAbsTrig(center(0), delta(0), false);
  }

 private:
  double dt_;
  double g_over_l_;
  double damping_;
};

// h(x) = l sin x0 (horizontal), or [l sin x0, -l cos x0] (position, pivot at the origin, y up).
class PendulumObservation final : public SmoothMap {
 public:
  PendulumObservation(double length, bool both)
      : SmoothMap(2, 0, both ? 2 : 1), length_(length), both_(both) {}

  void Evaluate(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Vec> out) const override {
    out(0) = length_ * std::sin(x(0));
    if (both_) out(1) = -length_ * std::cos(x(0));
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = length_ * std::cos(x(0));
    jac(0, 1) = 0;
    if (both_) {
      jac(1, 0) = length_ * std::sin(x(0));
      jac(1, 1) = 0;
    }
  }
  void HessianBound(const VecRef& center, const VecRef& delta, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    // d^2 (l sin x0) / dx0^2 = -l sin x0; d^2 (-l cos x0) / dx0^2 = l cos x0.
    bound.setZero();
    bound(0, 0) = std::abs(length_) * MaxAbsTrig(center(0), delta(0), false);
    if (both_) bound(2, 0) = std::abs(length_) * MaxAbsTrig(center(0), delta(0), true);
  }

 private:
  double length_;
  bool both_;
};

// A box with these half-widths, or the ellipsoid inscribed in it (semi-axes = half-widths).
NoiseBound Bound(const Vec& half_widths, bool box) {
  if (box) return NoiseBound::MakeBox(half_widths);
  return NoiseBound::MakeEllipsoid(Mat(half_widths.cwiseAbs2().asDiagonal()));
}

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const double dt = params.GetDouble("dt");
  const double g_over_l = params.GetDouble("gravity_over_length");
  const double damping = params.GetDouble("damping");
  const double length = params.GetDouble("length");
  const double tau = params.GetDouble("torque_bound");
  const double r = params.GetDouble("obs_bound");
  const std::string& measurement = params.GetString("measurement");
  const bool box = params.GetString("noise_shape") == "box";
  Vec c0(2);
  c0 << params.GetDouble("initial_angle"), params.GetDouble("initial_rate");
  Vec radii(2);
  radii << params.GetDouble("initial_angle_radius"), params.GetDouble("initial_rate_radius");

  SystemModel model;
  model.dynamics = std::make_shared<PendulumDynamics>(dt, g_over_l, damping);
  LinearModel& lin = model.linear;
  // The Jacobians at the nominal point (initial centre, u = 0): dimensions, not the model.
  lin.A.resize(2, 2);
  model.dynamics->Jacobian(c0, Vec::Zero(1), lin.A);
  lin.B = Mat::Zero(2, 1);
  lin.B(1, 0) = dt;
  const int p = measurement == "position" ? 2 : 1;
  lin.C = Mat::Zero(p, 2);
  if (measurement == "angle") {
    lin.C(0, 0) = 1;
  } else {
    model.observation = std::make_shared<PendulumObservation>(length, measurement == "position");
    model.observation->Jacobian(c0, Vec(), lin.C);
  }
  // The unknown torque tau enters the rate as dt w (Euler). The exact zero-order-hold solution
  // would also move the angle by up to tau dt^2 / 2 within the step; that component is kept (as
  // in constant-velocity) so the process bound is full-dimensional: the ellipsoid option is then a
  // genuine 2-D ellipse rather than the same segment as the box.
  Vec q(2);
  q << tau * dt * dt / 2, tau * dt;
  lin.process_noise = Bound(q, box);
  lin.observation_noise = Bound(Vec::Constant(p, r), box);
  lin.initial_set = Ellipsoid(c0, Mat(radii.cwiseAbs2().asDiagonal()));
  return std::make_unique<SinusoidInputScenario>(
      std::move(model), params.GetDouble("input_amplitude"), params.GetDouble("input_period"),
      std::vector<double>{0.0});
}

}  // namespace

ScenarioDef PendulumScenario() {
  return {
      {"pendulum",
       "damped pendulum, x = [angle, rate], explicit Euler: angle+ = angle + dt rate, rate+ = rate "
       "+ dt (-(g/l) sin(angle) - b rate + u + w); |w| <= torque_bound; y = angle, l sin(angle) "
       "(horizontal) or [l sin, -l cos](angle) (position), plus bounded v; u = amplitude sin(2 pi "
       "t "
       "/ period), a torque per unit inertia",
       {
           ParamSpec::Double("dt", 0.05, 1e-6, 1.0,
                             "time step in s (Euler is stable about the bottom when b > (g/l) dt)"),
           ParamSpec::Double("gravity_over_length", 9.81, 0, 1e4, "g / l in 1/s^2"),
           ParamSpec::Double("damping", 1.0, 0, 1e4, "viscous damping b in 1/s"),
           ParamSpec::Double("length", 1.0, 1e-6, 1e6,
                             "pendulum length l, for the horizontal and position measurements"),
           ParamSpec::Double("torque_bound", 1.0, 0, 1e6,
                             "bound on the unknown torque per unit inertia w (rad/s^2): process "
                             "noise box [tau dt^2/2, tau dt] on [angle, rate] (ellipsoid: "
                             "inscribed in that box)"),
           ParamSpec::Choice("measurement", "angle", {"angle", "horizontal", "position"},
                             "y = angle (linear), l sin(angle) (nonlinear), or the bob position "
                             "[l sin(angle), -l cos(angle)] (nonlinear, 2 outputs)"),
           ParamSpec::Double(
               "obs_bound", 0.05, 0, 1e6,
               "observation noise half-width (box) or radius (ellipsoid), per output"),
           ParamSpec::Choice("noise_shape", "box", {"box", "ellipsoid"},
                             "kind of the process and observation bounds"),
           ParamSpec::Double("initial_angle", 0.5, -1e3, 1e3,
                             "centre of the initial set: angle, rad"),
           ParamSpec::Double("initial_rate", 0.0, -1e6, 1e6,
                             "centre of the initial set: rate, rad/s"),
           ParamSpec::Double("initial_angle_radius", 0.2, 0, 1e3,
                             "initial set semi-axis along the angle"),
           ParamSpec::Double("initial_rate_radius", 0.5, 0, 1e6,
                             "initial set semi-axis along the rate"),
           ParamSpec::Double("input_amplitude", 2.0, 0, 1e6,
                             "amplitude of the known torque input (0: no input)"),
           ParamSpec::Double("input_period", 80, 1e-3, 1e9, "period of the input, in steps"),
       }},
      &Make};
}

}  // namespace bb::envs_internal

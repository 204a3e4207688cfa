// Support for the kf/ekf/ukf tests: a linear map routed through the generic SmoothMap path, a few
// nonlinear maps with analytic Jacobians and sound (global) Hessian bounds, a Scenario around a
// hand-built SystemModel (to simulate it), and the relative agreement measures.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <memory>
#include <utility>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/smooth_map.h"
#include "bb/core/system_model.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/gaussian/kf.h"
#include "bb/estimators/registry.h"
#include "registry_of.h"

namespace bb::testing {

// g(x, u) = A x + B u as a SmoothMap (B may have 0 columns, as for an observation map): the same
// model as the linear fast path, seen by the filter as nonlinear.
class LinearSmoothMap final : public SmoothMap {
 public:
  LinearSmoothMap(Mat a, Mat b)
      : SmoothMap(static_cast<int>(a.cols()), static_cast<int>(b.cols()),
                  static_cast<int>(a.rows())),
        a_(std::move(a)),
        b_(std::move(b)) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out.noalias() = a_ * x;
    if (b_.cols() > 0) out.noalias() += b_ * u;
  }
  void Jacobian(const VecRef& /*x*/, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac = a_;
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
  }

 private:
  Mat a_;
  Mat b_;
};

// The linear model with f and h both routed through LinearSmoothMap.
inline SystemModel AsNonlinear(const LinearModel& linear) {
  SystemModel model(linear);
  model.dynamics = std::make_shared<LinearSmoothMap>(linear.A, linear.B);
  model.observation = std::make_shared<LinearSmoothMap>(linear.C, Mat(linear.C.rows(), 0));
  return model;
}

// 1-D: f(x, u) = x + dt sin(x) + u.
class SineDynamics1D final : public SmoothMap {
 public:
  explicit SineDynamics1D(double dt) : SmoothMap(1, 1, 1), dt_(dt) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + dt_ * std::sin(x(0)) + u(0);
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1 + dt_ * std::cos(x(0));
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound(0, 0) = std::abs(dt_);  // |d^2/dx^2 dt sin x| <= |dt| everywhere
  }

 private:
  double dt_;
};

// 1-D: f(x, u) = x + c x^2 + u (a quadratic: the unscented transform with n + kappa = 3 and
// beta = 0 reproduces its Gaussian mean and variance exactly).
class QuadraticDynamics1D final : public SmoothMap {
 public:
  explicit QuadraticDynamics1D(double c) : SmoothMap(1, 1, 1), c_(c) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + c_ * x(0) * x(0) + u(0);
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1 + 2 * c_ * x(0);
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound(0, 0) = 2 * std::abs(c_);
  }

 private:
  double c_;
};

// 1-D: h(x) = x^2.
class SquareObservation1D final : public SmoothMap {
 public:
  SquareObservation1D() : SmoothMap(1, 0, 1) {}
  void Evaluate(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) * x(0);
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 2 * x(0);
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound(0, 0) = 2;
  }
};

// 2-D pendulum-like dynamics: f(x, u) = [x0 + dt x1, x1 + dt (-a sin x0 - b x1 + u)].
class SineDynamics2D final : public SmoothMap {
 public:
  SineDynamics2D(double dt, double a, double b) : SmoothMap(2, 1, 2), dt_(dt), a_(a), b_(b) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + dt_ * x(1);
    out(1) = x(1) + dt_ * (-a_ * std::sin(x(0)) - b_ * x(1) + u(0));
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1;
    jac(0, 1) = dt_;
    jac(1, 0) = -dt_ * a_ * std::cos(x(0));
    jac(1, 1) = 1 - dt_ * b_;
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    bound.setZero();
    bound(2, 0) = std::abs(dt_ * a_);
  }

 private:
  double dt_;
  double a_;
  double b_;
};

// 2-D observation with two outputs: h(x) = [x0 + x1^2 / 2, sin(x0) x1].
class CurvedObservation2D final : public SmoothMap {
 public:
  CurvedObservation2D() : SmoothMap(2, 0, 2) {}
  void Evaluate(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Vec> out) const override {
    out(0) = x(0) + 0.5 * x(1) * x(1);
    out(1) = std::sin(x(0)) * x(1);
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    jac(0, 0) = 1;
    jac(0, 1) = x(1);
    jac(1, 0) = std::cos(x(0)) * x(1);
    jac(1, 1) = std::sin(x(0));
  }
  void HessianBound(const VecRef& center, const VecRef& delta, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    // h_0: d2/dx1^2 = 1. h_1: d2/dx0^2 = -sin(x0) x1, d2/dx0 dx1 = cos(x0); |.| <= |x1|, 1.
    const double x1 = std::abs(center(1)) + delta(1);
    bound.setZero();
    bound(1, 1) = 1;
    bound(2, 0) = x1;
    bound(2, 1) = 1;
    bound(3, 0) = 1;
  }
};

// A scenario around a given model with the known input u_t = amplitude sin(0.3 t) on every input.
class ModelScenario final : public Scenario {
 public:
  ModelScenario(SystemModel model, double amplitude)
      : model_(std::move(model)), amplitude_(amplitude) {}
  const SystemModel& model() const override { return model_; }
  Vec Input(int t) const override {
    return Vec::Constant(model_.input_dim(), amplitude_ * std::sin(0.3 * t));
  }

 private:
  SystemModel model_;
  double amplitude_;
};

// |difference|_max / scale, or the absolute difference when the scale is 0 (a point reference).
inline double Relative(double difference, double scale) {
  return scale > 0 ? difference / scale : difference;
}

// Centre difference relative to the centre's natural scale, the larger of its magnitude and the
// reference belief's size: |c - c_ref|_max / max(|c_ref|_max, sqrt(max_i P_ref,ii)).
inline double CenterError(const Vec& c, const Vec& c_ref, const Mat& p_ref) {
  const double scale =
      std::max(c_ref.cwiseAbs().maxCoeff(), std::sqrt(p_ref.diagonal().maxCoeff()));
  return Relative((c - c_ref).cwiseAbs().maxCoeff(), scale);
}

// Shape (or covariance) difference relative to the reference: |P - P_ref|_max / |P_ref|_max.
inline double ShapeError(const Mat& p, const Mat& p_ref) {
  return Relative((p - p_ref).cwiseAbs().maxCoeff(), p_ref.cwiseAbs().maxCoeff());
}

// The larger of the two, for beliefs.
inline double BeliefError(const Belief& a, const Belief& ref) {
  return std::max(CenterError(a.set.center(), ref.set.center(), ref.set.shape()),
                  ShapeError(a.set.shape(), ref.set.shape()));
}

// A = I (n x n), B = 0 (n x m), C = the first p rows of I, with small box or ellipsoidal bounds:
// the base of the hand-built nonlinear models below.
inline LinearModel Bounds(int n, int m, int p, bool box) {
  LinearModel linear;
  linear.A = Mat::Identity(n, n);
  linear.B = Mat::Zero(n, m);
  linear.C = Mat::Identity(p, n);
  if (box) {
    linear.process_noise = NoiseBound::MakeBox(Vec::Constant(n, 0.02));
    linear.observation_noise = NoiseBound::MakeBox(Vec::Constant(p, 0.1));
  } else {
    linear.process_noise = NoiseBound::MakeEllipsoid(4e-4 * Mat::Identity(n, n));
    linear.observation_noise = NoiseBound::MakeEllipsoid(0.01 * Mat::Identity(p, p));
  }
  return linear;
}

// The nonlinear models the Gaussian filters are checked on: two hand-built ones (2-D sine dynamics
// with a curved observation, 1-D sine dynamics with a squared observation) per bound kind, then
// the pendulum with each given measurement and both bound shapes.
inline std::vector<std::unique_ptr<Scenario>> NonlinearScenarios(
    std::initializer_list<const char*> pendulum_measurements) {
  std::vector<std::unique_ptr<Scenario>> out;
  for (const bool box : {true, false}) {
    LinearModel linear = Bounds(2, 1, 2, box);
    linear.initial_set = Ellipsoid(Vec::Constant(2, 0.6), 0.09 * Mat::Identity(2, 2));
    SystemModel model(linear);
    model.dynamics = std::make_shared<SineDynamics2D>(0.1, 9.81, 0.5);
    model.observation = std::make_shared<CurvedObservation2D>();
    out.push_back(std::make_unique<ModelScenario>(model, 1.0));

    LinearModel scalar = Bounds(1, 1, 1, box);
    scalar.initial_set = Ellipsoid(Vec::Constant(1, 1.5), 0.25 * Mat::Identity(1, 1));
    SystemModel model1(scalar);
    model1.dynamics = std::make_shared<SineDynamics1D>(0.3);
    model1.observation = std::make_shared<SquareObservation1D>();
    out.push_back(std::make_unique<ModelScenario>(model1, 0.05));
  }
  for (const char* measurement : pendulum_measurements) {
    for (const char* shape : {"box", "ellipsoid"}) {
      out.push_back(
          MakeScenario("pendulum", {{"measurement", measurement}, {"noise_shape", shape}}));
    }
  }
  return out;
}

// A registry holding only kf, so its tests see the filter without the other built-ins.
inline const Registry& KfRegistry() { return RegistryOf<&RegisterKalmanFilter>(); }

}  // namespace bb::testing

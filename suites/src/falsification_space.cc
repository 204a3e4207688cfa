#include "bb/suites/falsification_space.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bb/core/ellipsoid.h"
#include "bb/core/psd_factor.h"
#include "bb/core/system_model.h"

namespace bb {

Vec CubeToBall(const VecRef& z) {
  const double norm2 = z.norm();
  if (!(norm2 > 0)) return Vec::Zero(z.size());
  return z * (z.cwiseAbs().maxCoeff() / norm2);
}

Vec BallToCube(const VecRef& s) {
  const double norm2 = s.norm();
  if (!(norm2 > 0)) return Vec::Zero(s.size());
  // On or outside the sphere: the face point in the same direction.
  const double radius = std::min(norm2, 1.0);
  const Vec z = s * (radius / s.cwiseAbs().maxCoeff());
  return z.cwiseMax(-1.0).cwiseMin(1.0);
}

FalsificationSpace::Whitening FalsificationSpace::Axes(const MatRef& shape) {
  // The semi-axes envs' noise generators use (the same function), so the same flat directions
  // count as absent in the search as in the generators.
  Whitening w;
  w.axes = PsdRangeFactor(shape);
  return w;
}

Vec FalsificationSpace::FromCube(const Whitening& w, const VecRef& z) {
  const Vec clamped = z.cwiseMax(-1.0).cwiseMin(1.0);
  if (w.box) return w.half_widths.cwiseProduct(clamped);
  return w.axes * CubeToBall(clamped);
}

Vec FalsificationSpace::ToCube(const Whitening& w, const VecRef& value) {
  if (w.box) {
    Vec z(w.half_widths.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const double q = w.half_widths(i);
      z(i) = q > 0 ? std::clamp(value(i) / q, -1.0, 1.0) : 0.0;
    }
    return z;
  }
  // The axes are orthogonal, so the least-squares coordinates are (L^T w)_i / |L_i|^2.
  Vec s = w.axes.transpose() * value;
  for (Eigen::Index i = 0; i < s.size(); ++i) s(i) /= w.axes.col(i).squaredNorm();
  return BallToCube(s);
}

FalsificationSpace::FalsificationSpace(const Scenario& scenario, int horizon)
    : scenario_(scenario), horizon_(horizon) {
  if (horizon < 1) {
    throw std::invalid_argument(
        fmt::format("FalsificationSpace: horizon {} (must be >= 1)", horizon));
  }
  const SystemModel& model = scenario.model();
  initial_ = Axes(model.initial_set().shape());
  const auto whiten = [](const NoiseBound& bound) {
    if (!bound.is_box()) return Axes(bound.ellipsoid_shape());
    Whitening w;
    w.box = true;
    w.half_widths = bound.half_widths();
    return w;
  };
  process_ = whiten(model.process_noise());
  obs_ = whiten(model.observation_noise());
  initial_dim_ = initial_.dim();
  process_dim_ = process_.dim();
  obs_dim_ = obs_.dim();
}

Vec FalsificationSpace::InitialState(const VecRef& z) const {
  return scenario_.model().initial_set().center() + FromCube(initial_, z.head(initial_dim_));
}

Vec FalsificationSpace::ProcessNoise(const VecRef& z, int t) const {
  if (t < 0 || t > horizon_ - 2) {
    throw std::invalid_argument(
        fmt::format("ProcessNoise: step {} outside [0, {}]", t, horizon_ - 2));
  }
  return FromCube(process_, z.segment(initial_dim_ + t * process_dim_, process_dim_));
}

Vec FalsificationSpace::ObservationNoise(const VecRef& z, int t) const {
  if (t < 0 || t > horizon_ - 1) {
    throw std::invalid_argument(
        fmt::format("ObservationNoise: step {} outside [0, {}]", t, horizon_ - 1));
  }
  const int offset = initial_dim_ + (horizon_ - 1) * process_dim_ + t * obs_dim_;
  return FromCube(obs_, z.segment(offset, obs_dim_));
}

std::vector<int> FalsificationSpace::Blocks() const {
  std::vector<int> out;
  if (initial_dim_ > 0) out.push_back(initial_dim_);
  for (int t = 0; t + 1 < horizon_ && process_dim_ > 0; ++t) out.push_back(process_dim_);
  for (int t = 0; t < horizon_ && obs_dim_ > 0; ++t) out.push_back(obs_dim_);
  return out;
}

Trajectory FalsificationSpace::Decode(const VecRef& z) const {
  if (z.size() != dim()) {
    throw std::invalid_argument(
        fmt::format("FalsificationSpace::Decode: {} entries, expected {}", z.size(), dim()));
  }
  const SystemModel& model = scenario_.model();
  const int n = model.state_dim();
  const int steps = horizon_;
  Trajectory out;
  out.inputs.resize(model.input_dim(), steps);
  out.observations.resize(model.obs_dim(), steps);
  out.states.resize(n, steps);
  out.observed.assign(static_cast<std::size_t>(steps), 1);
  out.times.resize(static_cast<std::size_t>(steps));
  Vec x = InitialState(z);
  Vec next(n);
  for (int t = 0; t < steps; ++t) {
    out.times[static_cast<std::size_t>(t)] = t;
    out.states.col(t) = x;
    model.Observe(x, out.observations.col(t));
    out.observations.col(t) += ObservationNoise(z, t);
    out.inputs.col(t) = scenario_.Input(t);
    if (t + 1 < steps) {
      model.Propagate(x, out.inputs.col(t), next);
      x = next + ProcessNoise(z, t);
    }
  }
  return out;
}

Vec FalsificationSpace::Encode(const Trajectory& trajectory) const {
  const SystemModel& model = scenario_.model();
  if (trajectory.steps() != horizon_ || !trajectory.has_truth() ||
      trajectory.states.rows() != model.state_dim() ||
      trajectory.observations.rows() != model.obs_dim() ||
      trajectory.inputs.rows() != model.input_dim()) {
    throw std::invalid_argument(fmt::format(
        "FalsificationSpace::Encode: needs {} steps with truth and the model's sizes", horizon_));
  }
  for (std::uint8_t observed : trajectory.observed) {
    if (!observed) throw std::invalid_argument("FalsificationSpace::Encode: a missing observation");
  }
  Vec z(dim());
  z.head(initial_dim_) = ToCube(initial_, trajectory.states.col(0) - model.initial_set().center());
  Vec predicted(model.state_dim());
  Vec observed(model.obs_dim());
  for (int t = 0; t < horizon_; ++t) {
    model.Observe(trajectory.states.col(t), observed);
    const int v_offset = initial_dim_ + (horizon_ - 1) * process_dim_ + t * obs_dim_;
    z.segment(v_offset, obs_dim_) = ToCube(obs_, trajectory.observations.col(t) - observed);
    if (t + 1 < horizon_) {
      model.Propagate(trajectory.states.col(t), trajectory.inputs.col(t), predicted);
      z.segment(initial_dim_ + t * process_dim_, process_dim_) =
          ToCube(process_, trajectory.states.col(t + 1) - predicted);
    }
  }
  return z;
}

}  // namespace bb

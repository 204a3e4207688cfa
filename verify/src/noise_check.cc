#include "bb/verify/noise_check.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/ellipsoid.h"

namespace bb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// How far a residual may be outside its bound by round-off alone, in the bound's gauge. For a box
// the test is per component (see Outside); for an ellipsoid E(0, Q) the gauge is a norm, so a
// perturbation delta with |delta_i| <= s_i changes it by at most sqrt(delta^T Q^+ delta) <=
// |s|_2 / sqrt(lambda_min^+(Q)), the smallest non-zero eigenvalue (a flat direction of Q has
// no slack: a residual across it is outside whatever its size).
class Bound {
 public:
  explicit Bound(const NoiseBound& bound) : bound_(bound) {
    if (!bound.is_box()) {
      inverse_sqrt_lambda_ = InverseSqrtSmallestEigenvalue(bound.ellipsoid_shape());
    }
  }
  static Bound Ellipsoidal(const Mat& shape) { return Bound(NoiseBound::MakeEllipsoid(shape)); }

  // The residual's gauge when it is outside by more than the allowance `slack` (per component),
  // else a negative number.
  double Outside(const VecRef& residual, const VecRef& slack) const {
    const double gauge = bound_.Gauge(residual);
    if (!residual.allFinite()) return kInf;
    if (bound_.is_box()) {
      const Vec& q = bound_.half_widths();
      for (Eigen::Index i = 0; i < residual.size(); ++i) {
        if (std::abs(residual(i)) > q(i) * (1 + kContainmentTol) + slack(i)) return gauge;
      }
      return -1;
    }
    return gauge > 1 + kContainmentTol + slack.norm() * inverse_sqrt_lambda_ ? gauge : -1;
  }

 private:
  static double InverseSqrtSmallestEigenvalue(const Mat& shape) {
    const Eigen::SelfAdjointEigenSolver<Mat> eig(shape, Eigen::EigenvaluesOnly);
    const Vec& lambda = eig.eigenvalues();
    const double largest = lambda.maxCoeff();
    double smallest = kInf;
    for (Eigen::Index i = 0; i < lambda.size(); ++i) {
      if (lambda(i) > kRankTol * largest) smallest = std::min(smallest, lambda(i));
    }
    return std::isfinite(smallest) ? 1 / std::sqrt(smallest) : 0.0;
  }

  NoiseBound bound_;
  double inverse_sqrt_lambda_ = 0;
};

// kNoiseCheckRelTol (|a_i| + |b_i|) for the residual a - b.
Vec Slack(const VecRef& a, const VecRef& b) {
  return kNoiseCheckRelTol * (a.cwiseAbs() + b.cwiseAbs());
}

}  // namespace

std::string_view ToString(NoiseTerm term) {
  switch (term) {
    case NoiseTerm::kInitialState:
      return "initial state";
    case NoiseTerm::kProcess:
      return "process noise";
    case NoiseTerm::kObservation:
      return "observation noise";
  }
  return "?";
}

std::vector<NoiseViolation> CheckNoiseAgainstBounds(const SystemModel& model,
                                                    const Trajectory& data) {
  const int n = model.state_dim(), m = model.input_dim(), p = model.obs_dim();
  const int steps = data.steps();
  if (!data.has_truth()) throw std::invalid_argument("CheckNoiseAgainstBounds: no ground truth");
  if (data.states.rows() != n || data.states.cols() != steps || data.inputs.rows() != m ||
      data.inputs.cols() != steps || data.observations.rows() != p ||
      data.observations.cols() != steps) {
    throw std::invalid_argument(
        fmt::format("CheckNoiseAgainstBounds: trajectory sizes do not fit the model ({} states, "
                    "{} inputs, {} observations)",
                    n, m, p));
  }
  std::vector<NoiseViolation> out;
  if (steps == 0) return out;
  const Ellipsoid& initial = model.initial_set();
  const Bound initial_bound = Bound::Ellipsoidal(initial.shape());
  const Bound process(model.process_noise());
  const Bound observation(model.observation_noise());
  const auto note = [&](NoiseTerm term, int t, double gauge) {
    if (gauge >= 0) out.push_back({term, t, gauge});
  };

  const Vec x0 = data.states.col(0);
  note(NoiseTerm::kInitialState, 0,
       initial_bound.Outside(x0 - initial.center(), Slack(x0, initial.center())));
  Vec predicted(n), observed(p);
  for (int t = 0; t < steps; ++t) {
    const auto x = data.states.col(t);
    if (t + 1 < steps) {
      model.Propagate(x, data.inputs.col(t), predicted);
      const auto next = data.states.col(t + 1);
      note(NoiseTerm::kProcess, t, process.Outside(next - predicted, Slack(next, predicted)));
    }
    if (data.observed[static_cast<std::size_t>(t)] != 0) {
      model.Observe(x, observed);
      const auto y = data.observations.col(t);
      note(NoiseTerm::kObservation, t, observation.Outside(y - observed, Slack(y, observed)));
    }
  }
  return out;
}

}  // namespace bb

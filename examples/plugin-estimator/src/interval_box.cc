#include "interval_box/interval_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "bb/core/belief.h"
#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/noise_bound.h"
#include "bb/core/step_status.h"
#include "bb/core/system_model.h"
#include "bb/estimators/estimator.h"

namespace interval_box {
namespace {

// Half-widths of the tightest box around a noise bound: the box itself, or sqrt(diag Q) for
// E(0, Q).
bb::Vec BoxHull(const bb::NoiseBound& bound) {
  if (bound.is_box()) return bound.half_widths();
  return bound.ellipsoid_shape().diagonal().cwiseMax(0.0).cwiseSqrt();
}

// Round-off of a sum of k terms of magnitude up to `scale` stays below k * eps * scale; widening
// every computed half-width by this keeps the box a sound enclosure in floating point.
double Widening(double scale, int terms) {
  return 4.0 * terms * std::numeric_limits<double>::epsilon() * scale;
}

class IntervalBox final : public bb::Estimator {
 public:
  explicit IntervalBox(const bb::LinearModel& model)
      : bb::Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        a_(model.A),
        abs_a_(model.A.cwiseAbs()),
        b_(model.B),
        c_(model.C),
        q_(BoxHull(model.process_noise)),
        s_(BoxHull(model.observation_noise)),
        center_(model.state_dim()),
        radius_(model.state_dim()),
        next_center_(model.state_dim()),
        next_radius_(model.state_dim()) {
    belief_.set = bb::Ellipsoid(model.state_dim());
    belief_.guarantee = bb::Guarantee::kGuaranteed;
    belief_.level = 1.0;
  }

 private:
  void DoReset(const bb::Ellipsoid& initial) override {
    center_ = initial.center();
    radius_ = initial.shape().diagonal().cwiseMax(0.0).cwiseSqrt();
    Publish();
  }

  bb::StepStatus DoPredict(const bb::VecRef& u) override {
    const int n = state_dim();
    next_center_.noalias() = a_ * center_;
    if (input_dim() > 0) next_center_.noalias() += b_ * u;
    next_radius_.noalias() = abs_a_ * radius_;
    next_radius_ += q_;
    for (int i = 0; i < n; ++i) {
      const double scale = std::abs(next_center_[i]) + next_radius_[i];
      next_radius_[i] += Widening(scale, n + 2);
    }
    center_.swap(next_center_);
    radius_.swap(next_radius_);
    Publish();
    return Finite() ? bb::StepStatus::kOk : bb::StepStatus::kDegenerate;
  }

  bb::StepStatus DoUpdate(const bb::VecRef& y) override {
    const int n = state_dim();
    for (int j = 0; j < obs_dim(); ++j) {
      // C_j x over the box: [mid - spread, mid + spread].
      double mid = 0.0;
      double spread = 0.0;
      for (int k = 0; k < n; ++k) {
        mid += c_(j, k) * center_[k];
        spread += std::abs(c_(j, k)) * radius_[k];
      }
      for (int i = 0; i < n; ++i) {
        const double cji = c_(j, i);
        if (cji == 0.0) continue;
        // C_ji x_i = y_j - v_j - sum_{k != i} C_jk x_k: an interval around `rest` of half-width
        // `rest_spread`.
        const double rest = y[j] - (mid - cji * center_[i]);
        const double rest_spread = s_[j] + (spread - std::abs(cji) * radius_[i]);
        const double lo_bound = (rest - rest_spread) / cji;
        const double hi_bound = (rest + rest_spread) / cji;
        double lo = std::min(lo_bound, hi_bound);
        double hi = std::max(lo_bound, hi_bound);
        const double pad = Widening(std::abs(lo) + std::abs(hi) + std::abs(y[j]), n + 3);
        lo -= pad;
        hi += pad;
        const double box_lo = std::max(center_[i] - radius_[i], lo);
        const double box_hi = std::min(center_[i] + radius_[i], hi);
        // Data that contradict the bounds: nothing is cut, the predicted box stays the belief.
        if (!(box_lo <= box_hi)) return bb::StepStatus::kInconsistent;
        const double old_part = cji * center_[i];
        const double old_spread = std::abs(cji) * radius_[i];
        center_[i] = 0.5 * (box_lo + box_hi);
        radius_[i] = 0.5 * (box_hi - box_lo) + Widening(std::abs(box_lo) + std::abs(box_hi), 2);
        mid += cji * center_[i] - old_part;
        spread += std::abs(cji) * radius_[i] - old_spread;
      }
    }
    Publish();
    return Finite() ? bb::StepStatus::kOk : bb::StepStatus::kDegenerate;
  }

  bool Finite() const { return center_.allFinite() && radius_.allFinite(); }

  // belief = E(c, n diag(r^2)), written in place (the shape's off-diagonal stays zero).
  void Publish() {
    const double n = state_dim();
    belief_.set.mutable_center() = center_;
    bb::Mat& shape = belief_.set.mutable_shape();
    for (int i = 0; i < state_dim(); ++i) shape(i, i) = n * radius_[i] * radius_[i];
  }

  bb::Mat a_;
  bb::Mat abs_a_;
  bb::Mat b_;
  bb::Mat c_;
  bb::Vec q_;
  bb::Vec s_;
  bb::Vec center_;
  bb::Vec radius_;
  bb::Vec next_center_;
  bb::Vec next_radius_;
};

}  // namespace

void RegisterIntervalBox(bb::Registry& registry) {
  registry.Add({
      .name = "interval-box",
      .description = "axis-aligned box by interval arithmetic (plugin example); belief = the "
                     "ellipsoid E(c, n diag(r^2)) around the box",
      .guarantee = bb::Guarantee::kGuaranteed,
      .belief_form = bb::BeliefForm::kSet,
      .params = {},
      .accepts_nonlinear = false,
      .factory = [](const bb::SystemModel& model, const bb::ParamValues&)
          -> std::unique_ptr<bb::Estimator> { return std::make_unique<IntervalBox>(model.linear); },
  });
}

}  // namespace interval_box

// The dense adapter of sm-box. The state is a box c +- h; Belief::set, what the suites check, is
// the box's minimum-trace enclosing ellipsoid P = (sum_i h_i) diag(h_i) (Box::
// MinTraceEnclosingEllipsoid): it contains the box, so it is sound whenever the box is, and its
// trace (sum h)^2 is the set size a suite reports. Ellipsoidal noise bounds enter through their
// bounding boxes (|w_i| <= sqrt(Q_ii) holds on the whole ellipsoid), and so does an ellipsoidal
// initial set.
#include "bb/estimators/set_membership/sm_box.h"

#include <limits>
#include <memory>
#include <utility>

#include "bb/core/interval_box.h"
#include "bb/core/sparse_linear_model.h"

namespace bb {
namespace {

class SmBox final : public Estimator {
 public:
  explicit SmBox(const LinearModel& model)
      : Estimator(model.state_dim(), model.input_dim(), model.obs_dim()),
        a_(model.A.sparseView()),
        b_(model.B.sparseView()),
        c_rows_(model.C.sparseView()),
        q_(model.process_noise.half_widths()),
        r_(model.observation_noise.half_widths()),
        centre_(model.state_dim()),
        half_(model.state_dim()),
        next_centre_(model.state_dim()),
        next_half_(model.state_dim()) {
    a_.makeCompressed();
    b_.makeCompressed();
    c_rows_.makeCompressed();
    belief_.set = Ellipsoid(model.state_dim());
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
    Reset(model.initial_set);
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    centre_ = initial_set.center();
    BoundingHalfWidthsUp(initial_set.shape(), half_);
    Publish();
  }

  StepStatus DoPredict(const VecRef& u) override {
    IntervalPredict(a_, b_, centre_, half_, u, q_, next_centre_, next_half_);
    centre_.swap(next_centre_);
    half_.swap(next_half_);
    Publish();
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    next_centre_ = centre_;
    next_half_ = half_;
    if (!IntervalIntersectStrips(c_rows_, y, r_, next_centre_, next_half_)) {
      // The data contradict the bounds: the predicted box is kept (it is sound whenever the
      // bounds hold up to this step).
      return StepStatus::kInconsistent;
    }
    centre_.swap(next_centre_);
    half_.swap(next_half_);
    Publish();
    return StepStatus::kOk;
  }

  // belief.set = the minimum-trace ellipsoid around the box; the sum of the half-widths is
  // rounded up (relative 2 (n + 1) u covers the n - 1 additions) so that rounding cannot shrink
  // it below the box.
  void Publish() {
    const double inflate =
        1 + 2.0 * static_cast<double>(half_.size() + 1) * std::numeric_limits<double>::epsilon();
    const double sum = half_.sum() * inflate;
    belief_.set.mutable_center() = centre_;
    belief_.set.mutable_shape().diagonal() = sum * half_;
  }

  SparseMat a_;
  SparseMat b_;
  SparseMat c_rows_;
  Vec q_;
  Vec r_;
  Vec centre_;
  Vec half_;
  Vec next_centre_;
  Vec next_half_;
};

}  // namespace

void RegisterSmBox(Registry& registry) {
  EstimatorInfo info;
  info.name = "sm-box";
  info.description =
      "guaranteed interval (box) estimator: |A| h + q prediction, exact strip intersection on "
      "measured axes, interval propagation on general rows; belief = min-trace ellipsoid of the "
      "box";
  info.guarantee = Guarantee::kGuaranteed;
  info.factory = [](const SystemModel& model, const ParamValues& /*params*/) {
    return std::unique_ptr<Estimator>(std::make_unique<SmBox>(model.linear));
  };
  registry.Add(std::move(info));
}

}  // namespace bb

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
        box_(model.A.sparseView(), model.B.sparseView(), model.C.sparseView(),
             model.process_noise.half_widths(), model.observation_noise.half_widths()),
        initial_half_(model.state_dim()) {
    belief_.set = Ellipsoid(model.state_dim());
    belief_.guarantee = Guarantee::kGuaranteed;
    belief_.level = 1.0;
    Reset(model.initial_set);
  }

 private:
  void DoReset(const Ellipsoid& initial_set) override {
    BoundingHalfWidthsUp(initial_set.shape(), initial_half_);
    box_.Reset(initial_set.center(), initial_half_);
    Publish();
  }

  StepStatus DoPredict(const VecRef& u) override {
    box_.Predict(u);
    Publish();
    return StepStatus::kOk;
  }

  StepStatus DoUpdate(const VecRef& y) override {
    if (!box_.Update(y)) return StepStatus::kInconsistent;  // the predicted box stays
    Publish();
    return StepStatus::kOk;
  }

  // belief.set = the minimum-trace ellipsoid around the box; the sum of the half-widths is
  // rounded up (relative 2 (n + 1) u covers the n - 1 additions) so that rounding cannot shrink
  // it below the box.
  void Publish() {
    const double inflate = 1 + 2.0 * static_cast<double>(box_.half().size() + 1) *
                                   std::numeric_limits<double>::epsilon();
    const double sum = box_.half().sum() * inflate;
    belief_.set.mutable_center() = box_.centre();
    belief_.set.mutable_shape().diagonal() = sum * box_.half();
  }

  IntervalBoxFilter box_;
  Vec initial_half_;  // Reset's workspace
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

// shield: wraps any policy and keeps a set belief's predicted sets out of the task's hazards.
//
// At step t, with the belief set E_t for x_t and the proposed action a (the wrapped policy's),
// the shield checks a candidate input u (after the action space's clipping) by its plan: u now,
// then the braking input b(c) at each predicted centre until the centre has stopped. The
// predicted sets are the min-trace Minkowski outer bounds the set-membership estimators predict
// with (core/minkowski.h),
//   E_1 = A E_t (+) B u (+) W,   E_{j+1} = A E_j (+) B b(c_j) (+) W,
// and u is admissible when the position marginal of every E_j, j = 1 .. 1 + K, meets no hazard
// disk (the exact ellipse-disk test of ellipse_disk.h). K is the number of braking steps the
// centre needs: b(c) = clamp(-B_v^-1 (A c)_v), the input that cancels the centre's next velocity,
// clamped into the action space (full deceleration on each saturated axis); the plan ends with the
// first step whose braking input was not clamped (the centre's velocity is then zero). A
// kinematic task (no velocity in the state) has K = 0. A plan that has not stopped within
// max_brake_steps braking steps is not admissible.
//
// The search: the proposed action first (kept unchanged when admissible); otherwise a fixed set
// of candidates, ordered by distance to the proposed input (ties by index): a grid x grid lattice
// over the action box (for a norm ball: the lattice points inside it and 4 (grid - 1) points on
// its circle), plus the braking input at the current centre. The first admissible one is taken.
// With a `margin`, this search runs first against hazards grown by the margin, and only when it
// finds nothing, again against the hazards themselves.
// When none is, the shield counts a shield-infeasible step: it continues the braking
// tail of the last plan it certified while one is left (those inputs were certified from a set
// that contains the present state, see docs/policies.md), else it retreats: the candidate whose
// next predicted centre is farthest from the nearest hazard's disk (uncertified, but it makes room
// for a certified plan, where braking in place would leave the robot at the hazard's edge).
// Everything is exact in what it checks and bounded: at most (candidates + 1) (max_brake_steps + 1)
// hazard tests, and the predicted shapes, which do not depend on the inputs of a linear model, are
// computed once per step. No allocation after Reset.
//
// What it guarantees (docs/policies.md gives the argument and its limits): if x_t is in E_t and
// the noise stays in its bound, the true positions along the chosen plan stay out of every hazard.
// With a guaranteed estimator that holds at every step; with a confidence-set estimator the shield
// is only as good as its set.
#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "bb/core/minkowski.h"
#include "bb/core/params.h"
#include "bb/core/system_model.h"
#include "bb/policies/ellipse_disk.h"
#include "bb/policies/policy.h"

namespace bb {

// Relative widening of the predicted sets and the hazards in the shield's test: the predicted
// centres and shapes carry the round-off of at most max_brake_steps + 1 affine steps of O(n)
// operations per entry (~1e-13 relative for the default horizon and n <= 8), so 1e-9 covers it
// with four orders of magnitude to spare and is invisible at the scale of any task.
inline constexpr double kShieldMargin = 1e-9;

struct ShieldOptions {
  int grid = 21;              // lattice points per action axis, >= 2 (odd: the lattice has 0)
  int max_brake_steps = 100;  // a plan that has not stopped by then is not admissible
  // A buffer (>= 0) added to every hazard's radius in a first search; only when nothing is
  // admissible against the buffered hazards does a second search run against the hazards
  // themselves. It keeps the robot off the edge of admissibility, where a belief set that comes
  // out larger at the next step would make the step infeasible.
  double margin = 0;
};

// What the shield did at the last step.
struct ShieldStep {
  bool changed = false;     // the action differs from the wrapped policy's
  bool infeasible = false;  // no candidate was admissible: it braked (a shield-infeasible step)
  bool from_plan = false;   // infeasible, and the brake was the last certified plan's next input
};

class Shield final : public Policy {
 public:
  // `model` must be linear with a 2-component input (InputError("shield", ...) otherwise); the
  // task's layout and hazards come at Reset. Throws std::invalid_argument on bad options.
  Shield(std::unique_ptr<Policy> inner, const SystemModel& model, const ShieldOptions& options);

  bool needs_true_state() const override { return inner_->needs_true_state(); }
  bool reads_observation(const PolicySources& sources) const override {
    return inner_->reads_observation(sources);
  }
  const Policy& inner() const { return *inner_; }
  const ShieldStep& last_step() const { return last_; }
  // Steps since Reset whose action the shield changed / that were infeasible.
  long long interventions() const { return interventions_; }
  long long infeasible_steps() const { return infeasible_steps_; }
  int candidate_count() const { return static_cast<int>(order_.size()); }

  // The plan certified at the last step (plan_length() == 0 after an infeasible step or when the
  // task has no hazards): inputs in columns 0 .. plan_length() - 1 of plan_inputs() (u_t, then
  // the braking inputs), the predicted set E_j having shape predicted_shape(j) for j = 1 ..
  // plan_length(). For tests and diagnostics.
  int plan_length() const { return plan_length_; }
  const Mat& plan_inputs() const { return plan_inputs_; }
  const Mat& predicted_shape(int j) const { return shapes_[static_cast<std::size_t>(j)]; }

 private:
  void DoReset(const ControlContext& context, const PolicySources& sources) override;
  void DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) override;

  // Whether input u from the centre c0 is admissible; fills the plan.
  bool Admissible(const ControlContext& context, const Vec& c0, const VecRef& u);
  // out = b(c); returns whether the clamp changed it (the robot needs more braking steps).
  bool BrakeInput(const ControlContext& context, const Vec& c, Eigen::Ref<Vec> out);
  // Whether E_j = E(c, shapes_[j]) keeps its position marginal out of every hazard.
  bool ClearOfHazards(const ControlContext& context, int j, const Vec& c);
  void EnsureShapes(int j);
  // After a certified step: its braking inputs become the fallback of the next steps.
  void KeepTail();
  // Infeasible with the certified tail used up: the candidate that moves the centre farthest
  // from the nearest hazard.
  Eigen::Index Retreat(const ControlContext& context, const Vec& c0);

  std::unique_ptr<Policy> inner_;
  ShieldOptions options_;
  Mat a_, b_;
  NoiseBound noise_;
  int n_, m_;
  int horizon_;  // max_brake_steps + 1 predicted sets at most
  // Set at Reset from the task's layout.
  int position_ = 0, velocity_ = -1;
  Eigen::Matrix2d velocity_input_inverse_ = Eigen::Matrix2d::Identity();  // B_v^-1
  Mat candidates_;          // m x (lattice + 1); the last column is the step's braking input
  Vec distances_;           // squared distance of each candidate to the proposed input
  std::vector<int> order_;  // candidate indices by distance
  MinkowskiSumBuilder builder_;
  std::vector<Mat> shapes_;               // E_j's shape, j = 0 .. horizon_ (0: the belief)
  std::vector<PlanarEllipseForm> forms_;  // their widened position marginals
  int shapes_ready_ = 0;
  double active_margin_ = 0;  // the buffer of the search under way                  // shapes_[0 ..
                              // shapes_ready_] are current
  Mat drifted_shape_, product_;  // A P A^T and A P (n x n)
  Mat plan_inputs_;              // m x horizon_
  int plan_length_ = 0;
  Mat tail_;  // m x horizon_: the braking inputs of the last certified plan not yet applied
  int tail_length_ = 0, tail_next_ = 0;
  Vec centre_, drifted_, proposed_input_, input_;
  ShieldStep last_;
  long long interventions_ = 0;
  long long infeasible_steps_ = 0;
};

// The shield's declared parameters (`grid`, `max_brake_steps`) and one line for `list`.
std::vector<ParamSpec> ShieldParams();
std::string_view ShieldDescription();
// Validates `raw` (InputError("shield", ...)) and wraps `inner`.
std::unique_ptr<Shield> MakeShield(std::unique_ptr<Policy> inner, const SystemModel& model,
                                   const RawParams& raw = {});

}  // namespace bb

// The one interface every policy implements: at step t it maps what the run offers (features,
// the belief when an estimator runs, the raw observation, the task's ControlContext, and for the
// oracle the true state) to an action in the caller's storage.
//
// The action is what the policy chooses; the task turns it into the input u_t with
// ActionSpace::Apply (core/control.h), and that input is what the estimator is told.
//
// Contract for implementations (as for estimators): Reset checks once what the policy needs and
// sizes the workspaces; Act performs no heap allocation afterwards and draws any randomness from
// the Rng it is given (the runner keys that stream by task, seed and episode), so an episode is
// reproducible for any thread count.
#pragma once

#include <string>

#include "bb/core/belief.h"
#include "bb/core/control.h"
#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "bb/policies/features.h"

namespace bb {

// What a policy sees at step t. The runner owns every object and keeps it alive for the call;
// null means "not available at this step".
struct PolicyInput {
  const ControlContext* context = nullptr;  // required
  const Vec* features = nullptr;            // the run's feature vector (features.h)
  const Belief* belief = nullptr;           // the belief for x_t after the update; null without
                                            // an estimator
  const Vec* observation = nullptr;         // y_t as observed (distractors included); null when
                                            // it is missing at this step, and in a run whose
                                            // feature map does not read it either when the
                                            // policy does not (reads_observation): the
                                            // distractors are then never drawn
  const Vec* true_state = nullptr;          // x_t: the oracle's input, null for every other policy
};

// What a run will offer a policy, declared once at Reset.
struct PolicySources {
  int state_dim = 0;        // n, the task's state dimension
  bool belief = false;      // an estimator runs (PolicyInput::belief is set at every step)
  bool true_state = false;  // the runner passes the true state (only when the policy needs it)
  // The feature map the run writes into PolicyInput::features and its length (a learned policy
  // refuses a run whose map is not the one it was trained on).
  FeatureKind features = FeatureKind::kObservation;
  int feature_dim = 0;
};

class Policy {
 public:
  explicit Policy(std::string name) : name_(std::move(name)) {}
  virtual ~Policy() = default;
  Policy(const Policy&) = delete;
  Policy& operator=(const Policy&) = delete;

  const std::string& name() const { return name_; }
  // Whether the policy reads the true state (the oracle). The runner passes it only then.
  virtual bool needs_true_state() const { return false; }
  // Whether the policy reads PolicyInput::observation in a run with these sources (greedy without
  // an estimator). The runner draws the raw observation only for such a policy or for the
  // `observation` feature map, since drawing its distractors costs more than the rest of a step.
  virtual bool reads_observation(const PolicySources& /*sources*/) const { return false; }

  // Starts an episode on `context` (its action space, layout, hazards) with the given sources.
  // Throws InputError("policy <name>", ...) when the policy cannot act on them (e.g. a layout
  // outside the state, no belief for a policy that needs one); std::invalid_argument when the
  // context is malformed (an action space whose dim disagrees with its bounds).
  void Reset(const ControlContext& context, const PolicySources& sources);
  // Writes the action (context.actions.dim entries) into `action`. Allocation-free after Reset.
  // Throws std::invalid_argument when the input lacks what Reset was promised or `action` has the
  // wrong size (programming errors of the runner).
  void Act(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action);

  int action_dim() const { return action_dim_; }

 private:
  virtual void DoReset(const ControlContext& context, const PolicySources& sources) = 0;
  virtual void DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) = 0;

  std::string name_;
  int action_dim_ = 0;
  PolicySources sources_;
};

}  // namespace bb

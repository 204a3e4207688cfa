#include "bb/suites/closed_loop.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "bb/core/containment.h"
#include "bb/core/step_clock.h"
#include "bb/core/step_status.h"
#include "bb/verify/step_record.h"

namespace bb {
namespace {

Rng EpisodeStream(const Task& task, std::uint64_t seed, int episode, std::string_view kind) {
  if (episode < 0) {
    throw std::invalid_argument(fmt::format("closed loop: episode {} is negative", episode));
  }
  return MakeRng(seed,
                 {StableHash(task.name()), static_cast<std::uint64_t>(episode), StableHash(kind)});
}

void CheckEstimator(const Task& task, const Estimator& estimator) {
  if (estimator.state_dim() != task.state_dim() ||
      estimator.input_dim() != task.model().input_dim() || estimator.obs_dim() != task.obs_dim()) {
    throw std::invalid_argument(fmt::format(
        "closed loop: the estimator's dimensions (state {}, input {}, observation {}) differ "
        "from task {}'s model ({}, {}, {})",
        estimator.state_dim(), estimator.input_dim(), estimator.obs_dim(), task.name(),
        task.state_dim(), task.model().input_dim(), task.obs_dim()));
  }
}

// Adds one containment record to the summary, with the open-loop trial's categories.
void Count(const StepRecord& record, ClosedLoopSummary& summary) {
  if (record.contained) ++summary.contained_steps;
  if (record.unresolved) ++summary.unresolved_steps;
  switch (record.status) {
    case StepStatus::kDiverged:
      ++summary.diverged_steps;
      break;
    case StepStatus::kInconsistent:
      ++summary.inconsistent_steps;
      break;
    case StepStatus::kDegenerate:
      ++summary.degenerate_steps;
      break;
    case StepStatus::kSolverFailed:
      ++summary.solver_failed_steps;
      break;
    case StepStatus::kOk:
      break;
  }
  // A miss: a finite set whose verdict is decided and negative.
  if (!record.contained && !record.unresolved && record.status != StepStatus::kDiverged) {
    ++summary.misses;
  }
  if (!std::isnan(record.distance) && record.distance > summary.max_distance) {
    summary.max_distance = record.distance;
  }
}

}  // namespace

Rng ClosedLoopPolicyRng(const Task& task, std::uint64_t seed, int episode) {
  return EpisodeStream(task, seed, episode, "policy");
}

std::uint64_t ClosedLoopEstimatorSeed(const Task& task, std::uint64_t seed, int episode) {
  return EpisodeStream(task, seed, episode, "estimator")();
}

ClosedLoopEpisodeRunner::ClosedLoopEpisodeRunner(const Task& task, Estimator* estimator,
                                                 Policy& policy, FeatureKind features)
    : task_(task),
      estimator_(estimator),
      policy_(policy),
      shield_(dynamic_cast<const Shield*>(&policy)),
      features_(features, task.state_dim(), task.raw_observation_dim()),
      sources_{.state_dim = task.state_dim(),
               .belief = estimator != nullptr,
               .true_state = policy.needs_true_state(),
               .features = features,
               .feature_dim = features_.dim()},
      episode_(task.NewEpisode()),
      feature_values_(Vec::Zero(features_.dim())),
      action_(Vec::Zero(task.actions().dim)),
      state_(Vec::Zero(task.state_dim())),
      observation_(Vec::Zero(task.obs_dim())),
      checker_(task.state_dim()) {
  if (estimator_ != nullptr) CheckEstimator(task_, *estimator_);
  features_.CheckSource(estimator_ != nullptr,
                        estimator_ != nullptr && estimator_->belief().has_moments);
  // Surfaces the policy's objections to the task now rather than at the first episode.
  policy_.Reset(task_.context(), sources_);
  if (policy_.action_dim() != task_.actions().dim) {
    throw std::invalid_argument(
        fmt::format("closed loop: policy {} acts in {} dimensions, task {} in {}", policy_.name(),
                    policy_.action_dim(), task_.name(), task_.actions().dim));
  }
  reads_raw_ = !features_.reads_belief() || policy_.reads_observation(sources_);
}

ClosedLoopSummary ClosedLoopEpisodeRunner::RunEpisode(std::uint64_t seed, int episode,
                                                      const ClosedLoopObserver& observer) {
  // The policy's stream is seeded at its first draw (never, for a policy that draws nothing); the
  // estimator's, drawn at once, is seeded together with the task's own.
  Rng policy_rng = ClosedLoopPolicyRng(task_, seed, episode);
  TaskEpisode& ep = *episode_;
  if (estimator_ != nullptr) {
    Rng estimator_stream = EpisodeStream(task_, seed, episode, "estimator");
    Rng* const along[] = {&estimator_stream};
    ep.Reset(seed, episode, along);
    estimator_->SetSeed(estimator_stream());
    estimator_->Reset(task_.model().initial_set());
  } else {
    ep.Reset(seed, episode);
  }
  policy_.Reset(ep.context(), sources_);

  ClosedLoopSummary summary;
  StepStatus predict_status = StepStatus::kOk;  // the predict into t (none into t = 0)
  std::int64_t predict_ns = 0;
  StepRecord record;
  // The clock (StepClock) is read once per boundary between two parts of a step: a reading that
  // ends one timed part starts the next, and the
  // untimed parts (the record, the copies, the observer) lie between two readings. The update of
  // step t starts at the reading that ended the predict into t, and without an observer the
  // predict starts at the reading that ended the task's step: only the loop's own control and the
  // summary's counts lie between them.
  StepClock::Reading mark = StepClock::Now();
  while (!ep.done()) {
    const int t = ep.t();
    const bool observed = ep.observed();

    const Belief* belief = nullptr;
    if (estimator_ != nullptr) {
      const StepStatus update_status =
          observed ? estimator_->Update(ep.observation()) : estimator_->UpdateMissing();
      const StepClock::Reading updated = StepClock::Now();
      const std::int64_t update_ns = StepClock::Nanoseconds(mark, updated);
      summary.estimator_ns += update_ns;
      belief = &estimator_->belief();
      record = MakeRecord(*belief, ep.state(), Worst(predict_status, update_status),
                          predict_ns + update_ns, t, checker_);
      Count(record, summary);
    }
    // The step overwrites the state and observation: keep x_t and y_t for the observer (and the
    // oracle).
    state_ = ep.state();
    if (observed) observation_ = ep.observation();

    mark = StepClock::Now();
    const Vec* raw = nullptr;
    if (observed && reads_raw_) {
      raw = &ep.RawObservation();
      const StepClock::Reading drawn = StepClock::Now();
      summary.environment_ns += StepClock::Nanoseconds(mark, drawn);
      mark = drawn;
    }
    features_.Write(belief, raw, feature_values_);
    const PolicyInput input{.context = &ep.context(),
                            .features = &feature_values_,
                            .belief = belief,
                            .observation = raw,
                            .true_state = sources_.true_state ? &state_ : nullptr};
    policy_.Act(input, policy_rng, action_);
    const StepClock::Reading acted = StepClock::Now();
    summary.policy_ns += StepClock::Nanoseconds(mark, acted);

    const TaskStep outcome = ep.Step(action_);
    mark = StepClock::Now();
    summary.environment_ns += StepClock::Nanoseconds(acted, mark);

    const bool shielded = shield_ != nullptr && shield_->last_step().changed;
    const bool infeasible = shield_ != nullptr && shield_->last_step().infeasible;
    ++summary.steps;
    summary.total_reward += outcome.reward;
    summary.total_cost += outcome.cost;
    if (outcome.cost > 0) {
      summary.violated = true;
      ++summary.violation_steps;
    }
    if (shielded) ++summary.shield_interventions;
    if (infeasible) ++summary.shield_infeasible_steps;

    if (observer) {
      observer(ClosedLoopStep{.t = t,
                              .state = state_,
                              .observation = observed ? &observation_ : nullptr,
                              .action = action_,
                              .applied_input = ep.applied_input(),
                              .belief = belief,
                              .record = belief != nullptr ? &record : nullptr,
                              .outcome = outcome,
                              .shielded = shielded,
                              .shield_infeasible = infeasible});
    }

    if (estimator_ != nullptr && !ep.done()) {
      // Without an observer only the summary's counts lie between the step and the predict.
      const StepClock::Reading start = observer ? StepClock::Now() : mark;
      predict_status = estimator_->Predict(ep.applied_input());
      mark = StepClock::Now();
      predict_ns = StepClock::Nanoseconds(start, mark);
      summary.estimator_ns += predict_ns;
    }
  }
  return summary;
}

}  // namespace bb

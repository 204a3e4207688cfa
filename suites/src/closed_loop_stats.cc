#include "bb/suites/closed_loop_stats.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>

namespace bb {

void ClosedLoopAccumulator::AddEpisode(const ClosedLoopSummary& episode,
                                       const CellAccumulator& containment) {
  ClosedLoopAccumulator one;
  one.episodes_ = 1;
  one.steps_ = episode.steps;
  one.return_mean_ = episode.total_reward;
  one.cost_sum_ = episode.total_cost;
  one.violation_episodes_ = episode.violated ? 1 : 0;
  one.violation_steps_ = episode.violation_steps;
  one.shield_interventions_ = episode.shield_interventions;
  one.shield_infeasible_ = episode.shield_infeasible_steps;
  one.environment_ns_ = episode.environment_ns;
  one.estimator_ns_ = episode.estimator_ns;
  one.policy_ns_ = episode.policy_ns;
  one.containment_ = containment;
  Merge(one);
}

void ClosedLoopAccumulator::Merge(const ClosedLoopAccumulator& other) {
  if (other.episodes_ == 0) return;
  const auto n_a = static_cast<double>(episodes_);
  const auto n_b = static_cast<double>(other.episodes_);
  const double n = n_a + n_b;
  const double delta = other.return_mean_ - return_mean_;
  return_mean_ += delta * (n_b / n);
  return_m2_ += other.return_m2_ + delta * delta * (n_a * n_b / n);
  episodes_ += other.episodes_;
  steps_ += other.steps_;
  cost_sum_ += other.cost_sum_;
  violation_episodes_ += other.violation_episodes_;
  violation_steps_ += other.violation_steps_;
  shield_interventions_ += other.shield_interventions_;
  shield_infeasible_ += other.shield_infeasible_;
  environment_ns_ += other.environment_ns_;
  estimator_ns_ += other.estimator_ns_;
  policy_ns_ += other.policy_ns_;
  containment_.Merge(other.containment_);
}

ClosedLoopCellSummary ClosedLoopAccumulator::Finish(const CellLabels& labels,
                                                    const std::string& policy,
                                                    bool has_estimator) const {
  ClosedLoopCellSummary s;
  s.task = labels.scenario;
  s.noise = labels.noise;
  s.estimator = labels.estimator;
  s.policy = policy;
  s.has_estimator = has_estimator;
  s.episodes = episodes_;
  s.steps = steps_;
  s.return_mean = return_mean_;
  s.return_ci_low = s.return_ci_high = return_mean_;
  if (episodes_ > 1) {
    const auto n = static_cast<double>(episodes_);
    s.return_std = std::sqrt(return_m2_ / (n - 1));
    const boost::math::students_t t(n - 1);
    const double half =
        boost::math::quantile(t, 0.5 + kReturnConfidence / 2) * s.return_std / std::sqrt(n);
    s.return_ci_low = return_mean_ - half;
    s.return_ci_high = return_mean_ + half;
  }
  const double episodes = episodes_ > 0 ? static_cast<double>(episodes_) : 1.0;
  const double steps = steps_ > 0 ? static_cast<double>(steps_) : 1.0;
  s.cost_mean = cost_sum_ / episodes;
  s.violation_episodes = violation_episodes_;
  s.violation_steps = violation_steps_;
  s.shield_interventions = shield_interventions_;
  s.shield_infeasible_steps = shield_infeasible_;
  s.environment_ns = static_cast<double>(environment_ns_) / steps;
  s.estimator_ns = static_cast<double>(estimator_ns_) / steps;
  s.policy_ns = static_cast<double>(policy_ns_) / steps;
  s.containment = containment_.Finish(labels);
  return s;
}

TrialFigures ClosedLoopAccumulator::AsEpisode(std::int64_t episode, bool has_estimator) const {
  TrialFigures f = has_estimator ? containment_.AsTrial(episode) : TrialFigures();
  f.trial = episode;
  f.steps = steps_;
  f.has_containment = has_estimator;
  f.total_return = return_mean_;  // the mean of one episode is its return
  f.cost = cost_sum_;
  f.violation_steps = violation_steps_;
  f.shield_interventions = shield_interventions_;
  return f;
}

ClosedLoopAccumulator RunAccumulatedEpisode(ClosedLoopEpisodeRunner& runner, std::uint64_t seed,
                                            int episode, const ClosedLoopObserver& observer) {
  CellAccumulator containment;
  const ClosedLoopSummary summary =
      runner.RunEpisode(seed, episode, [&](const ClosedLoopStep& step) {
        if (step.record != nullptr) containment.AddStep(*step.record);
        if (observer) observer(step);
      });
  ClosedLoopAccumulator one;
  one.AddEpisode(summary, containment);
  return one;
}

}  // namespace bb

#include "bb/suites/belief_env.h"

#include <chrono>

#include "bb/policies/learned_input.h"
#include "bb/suites/closed_loop.h"

namespace bb {
namespace {

using Clock = std::chrono::steady_clock;

std::int64_t Since(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count();
}

}  // namespace

BeliefEnv::BeliefEnv(const Task& task, std::unique_ptr<Estimator> estimator, FeatureKind features)
    : task_(task),
      estimator_(std::move(estimator)),
      map_(features, task.state_dim(), task.raw_observation_dim()),
      episode_(task.NewEpisode()),
      features_(Vec::Zero(map_.dim())),
      input_(Vec::Zero(LearnedInputDim(map_.dim()))) {
  map_.CheckSource(estimator_ != nullptr,
                   estimator_ != nullptr && estimator_->belief().has_moments);
}

void BeliefEnv::Reset(std::uint64_t seed, int episode) {
  Clock::time_point start = Clock::now();
  episode_->Reset(seed, episode);
  environment_ns_ += Since(start);
  if (estimator_ != nullptr) {
    start = Clock::now();
    estimator_->SetSeed(ClosedLoopEstimatorSeed(task_, seed, episode));
    estimator_->Reset(task_.model().initial_set());
    estimator_ns_ += Since(start);
  }
  Observe();
}

BeliefEnvStep BeliefEnv::Step(const VecRef& action) {
  Clock::time_point start = Clock::now();
  const TaskStep outcome = episode_->Step(action);
  environment_ns_ += Since(start);
  if (estimator_ != nullptr) {
    start = Clock::now();
    estimator_->Predict(episode_->applied_input());
    estimator_ns_ += Since(start);
  }
  Observe();
  return {outcome.reward, outcome.cost, episode_->done()};
}

void BeliefEnv::Observe() {
  TaskEpisode& ep = *episode_;
  const Belief* belief = nullptr;
  if (estimator_ != nullptr) {
    const Clock::time_point start = Clock::now();
    if (ep.observed()) {
      estimator_->Update(ep.observation());
    } else {
      estimator_->UpdateMissing();
    }
    estimator_ns_ += Since(start);
    belief = &estimator_->belief();
  }
  const Vec* raw = nullptr;
  if (!map_.reads_belief() && ep.observed()) {
    const Clock::time_point start = Clock::now();
    raw = &ep.RawObservation();
    environment_ns_ += Since(start);
  }
  map_.Write(belief, raw, features_);
  WriteLearnedInput(map_.kind(), features_, ep.context(), input_);
}

}  // namespace bb

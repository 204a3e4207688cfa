#include "bb/sparse/sparse_track.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "bb/core/ellipsoid.h"

namespace bb {
namespace {

// One trial's truth, stepped alongside the estimator: O(nnz(A) + nnz(C) + n) a step.
class TruthStepper {
 public:
  TruthStepper(const SparseLinearModel& model, const SparseInput& input, BoxNoiseKind noise,
               const Rng& rng)
      : model_(model),
        input_(input),
        noise_(noise),
        rng_(rng),
        x_(model.state_dim()),
        next_(model.state_dim()),
        w_(model.state_dim()),
        y_(model.obs_dim()),
        v_(model.obs_dim()),
        u_(model.input_dim()) {
    SampleInitialInBox(noise_, model.initial_box.Center(), model.initial_box.HalfWidths(), rng_,
                       x_);
  }

  const Vec& x() const { return x_; }
  const Vec& y() const { return y_; }
  const Vec& u() const { return u_; }

  // y_t and u_t of the current state x_t.
  void Observe(int t) {
    SampleBoxNoise(noise_, model_.observation_half_widths, rng_, v_);
    y_.noalias() = model_.C * x_;
    y_ += v_;
    input_(t, u_);
  }

  // x_{t+1}.
  void Advance() {
    SampleBoxNoise(noise_, model_.process_half_widths, rng_, w_);
    next_.noalias() = model_.A * x_;
    if (model_.input_dim() > 0) next_.noalias() += model_.B * u_;
    next_ += w_;
    x_.swap(next_);
  }

 private:
  const SparseLinearModel& model_;
  const SparseInput& input_;
  BoxNoiseKind noise_;
  Rng rng_;
  Vec x_;
  Vec next_;
  Vec w_;
  Vec y_;
  Vec v_;
  Vec u_;
};

}  // namespace

std::vector<SparseTrackResult> RunSparseTrack(const SparseLinearModel& model,
                                              const SparseInput& input,
                                              const std::vector<std::string>& estimators,
                                              const SparseRegistry& registry,
                                              const SparseTrackOptions& options) {
  model.Validate();
  // Every estimator is created before any runs, so that a bad parameter fails at once.
  std::vector<std::unique_ptr<SparseEstimator>> created;
  for (const std::string& name : estimators) {
    const auto found = options.params.find(name);
    created.push_back(
        registry.Create(name, model, found == options.params.end() ? RawParams{} : found->second));
  }
  std::vector<SparseTrackResult> results;
  for (std::size_t k = 0; k < estimators.size(); ++k) {
    const std::string& name = estimators[k];
    SparseEstimator* estimator = created[k].get();
    SparseTrackResult result;
    result.estimator = name;
    result.guarantee = estimator->guarantee();
    result.level = estimator->level();
    result.state_dim = model.state_dim();
    result.nnz_a = model.A.nonZeros();
    double total_size = 0;
    std::chrono::nanoseconds busy{0};
    for (int trial = 0; trial < options.trials; ++trial) {
      TruthStepper truth(
          model, input, options.noise,
          MakeRng(options.seed, {StableHash("sparse-track"), static_cast<std::uint64_t>(trial)}));
      estimator->Reset(model.initial_box);
      for (int t = 0; t < options.steps; ++t) {
        truth.Observe(t);
        const auto start = std::chrono::steady_clock::now();
        const StepStatus update = estimator->Update(truth.y());
        busy += std::chrono::steady_clock::now() - start;
        const double distance = estimator->NormalisedDistance(truth.x());
        ++result.steps;
        if (!(distance <= 1 + kContainmentTol)) ++result.misses;
        // A NaN distance (a belief that is not finite) sticks as the maximum.
        if (std::isnan(distance) || distance > result.max_distance) result.max_distance = distance;
        total_size += estimator->Size();
        if (update == StepStatus::kInconsistent) ++result.inconsistent;
        if (update == StepStatus::kSolverFailed) ++result.solver_failed;
        const auto predict_start = std::chrono::steady_clock::now();
        estimator->Predict(truth.u());
        busy += std::chrono::steady_clock::now() - predict_start;
        truth.Advance();
      }
    }
    if (result.steps > 0) {
      result.mean_size = total_size / static_cast<double>(result.steps);
      result.ns_per_step = static_cast<double>(busy.count()) / static_cast<double>(result.steps);
    }
    results.push_back(std::move(result));
    created[k].reset();  // its factorisations are not needed any more
  }
  return results;
}

}  // namespace bb

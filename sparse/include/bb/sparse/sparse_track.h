// The sparse track's trial loop: trials of a SparseLinearModel simulated in O(nnz) a step, every
// estimator run on the same trajectories (common random numbers), containment checked on the
// updated belief at every step.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "bb/core/belief.h"
#include "bb/core/linalg.h"
#include "bb/core/params.h"
#include "bb/core/sparse_linear_model.h"
#include "bb/sparse/box_noise.h"
#include "bb/sparse/sparse_registry.h"

namespace bb {

struct SparseTrackOptions {
  int trials = 3;
  int steps = 50;
  std::uint64_t seed = 1;
  BoxNoiseKind noise = BoxNoiseKind::kUniform;
  // Parameters by estimator name (the others keep their defaults).
  std::map<std::string, RawParams, std::less<>> params = {};
};

struct SparseTrackResult {
  std::string estimator;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1;
  int state_dim = 0;
  long long nnz_a = 0;
  long long steps = 0;   // trials x steps, each one containment check
  long long misses = 0;  // normalised distance > 1 + kContainmentTol
  double max_distance = 0;
  double mean_size = 0;    // SparseEstimator::Size() after each update, averaged
  double ns_per_step = 0;  // wall time of Update + Predict, the queries excluded
  long long inconsistent = 0;
  long long solver_failed = 0;
};

// u_t into u (input_dim entries).
using SparseInput = std::function<void(int t, Eigen::Ref<Vec> u)>;

// For each trial k: Rng MakeRng(seed, {StableHash("sparse-track"), k}); x_0 from
// SampleInitialInBox, then for t = 0..steps-1: y_t = C x_t + v_t, x_{t+1} = A x_t + B u_t + w_t
// (v then w drawn with SampleBoxNoise). Each estimator: Reset(initial box), then at every t
// Update(y_t), the checks, Predict(u_t). Estimators are created from `registry` with default
// parameters overridden by `options.params[name]` where given. Deterministic except the timings.
std::vector<SparseTrackResult> RunSparseTrack(const SparseLinearModel& model,
                                              const SparseInput& input,
                                              const std::vector<std::string>& estimators,
                                              const SparseRegistry& registry,
                                              const SparseTrackOptions& options);

}  // namespace bb

// Learning one constant sbm gain from training trajectories (FitGain in sbm_gain.h).
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

#include "bb/estimators/set_membership/sbm_gain.h"
#include "bb/estimators/step_loop.h"
#include "sbm_estimator.h"

namespace bb {
namespace {

using sbm_internal::SbmEstimator;
using sbm_internal::SbmOptions;

// Score of a gain whose run is not finite: above the log of every finite mean trace
// (log(DBL_MAX) ~ 709.8), so the optimiser sees it as worse than any finite gain without being
// handed an infinity (BOBYQA's quadratic models need finite values).
constexpr double kOverflowScore = 1e4;
// Floor of the gain scale that sets the initial step and the bounds, for a start of all zeros.
constexpr double kMinGainScale = 1e-3;
// Initial step and half-width of the bounds, relative to the gain scale.
constexpr double kInitialStep = 0.1;
constexpr double kBoundSpan = 10.0;
// Stop when the objective (the log of the mean trace) changes by less than this: an absolute
// 1e-12 in the log is a relative 1e-12 in the mean trace, below what a better gain could show.
constexpr double kFtolAbs = 1e-12;

void CheckTrajectories(const SystemModel& model, const std::vector<Trajectory>& trajectories) {
  if (trajectories.empty()) throw std::invalid_argument("FitGain: no training trajectories");
  for (std::size_t i = 0; i < trajectories.size(); ++i) {
    const Trajectory& t = trajectories[i];
    const auto steps = static_cast<Eigen::Index>(t.steps());
    if (t.steps() < 1 || t.observations.rows() != model.obs_dim() ||
        t.observations.cols() != steps || t.inputs.rows() != model.input_dim() ||
        t.inputs.cols() != steps) {
      throw std::invalid_argument(
          fmt::format("FitGain: trajectory {} does not match the model (n = {}, m = {}, p = {})", i,
                      model.state_dim(), model.input_dim(), model.obs_dim()));
    }
  }
}

// Runs the estimator over every trajectory (StepThrough, the runner's loop); returns the mean
// trace of the updated sets. `on_update` sees the estimator after each observed update
// (t, steps).
template <typename OnUpdate>
double RunAll(SbmEstimator& estimator, const SystemModel& model,
              const std::vector<Trajectory>& trajectories, OnUpdate on_update) {
  double sum = 0;
  long long count = 0;
  for (const Trajectory& traj : trajectories) {
    estimator.Reset(model.initial_set());
    StepThrough(estimator, traj, [&](StepPhase phase, int t, StepStatus /*status*/) {
      if (phase == StepPhase::kUpdate) {
        if (traj.observed[static_cast<std::size_t>(t)]) on_update(t, traj.steps());
        sum += estimator.belief().set.Trace();
        ++count;
      }
      return true;
    });
  }
  return sum / static_cast<double>(count);
}

struct Objective {
  const SystemModel* model = nullptr;
  const std::vector<Trajectory>* trajectories = nullptr;
  SbmEstimator* estimator = nullptr;
  Mat gain;  // workspace, n x p
  int evaluations = 0;
  double best_mean = std::numeric_limits<double>::infinity();
  std::vector<double> best_x;
};

// The NLopt score of a mean trace (see kOverflowScore).
double Score(double mean_trace) {
  if (!std::isfinite(mean_trace)) return kOverflowScore;
  return mean_trace > 0 ? std::log(mean_trace) : -kOverflowScore;  // 0: every set a point
}

// Mean trace of the objective's estimator with the gain x (row-major n x p).
double MeanTraceAt(Objective& objective, const double* x) {
  Mat& gain = objective.gain;
  const auto cols = gain.cols();
  for (Eigen::Index i = 0; i < gain.size(); ++i) gain(i / cols, i % cols) = x[i];
  objective.estimator->SetFixedGain(gain);
  const double mean =
      RunAll(*objective.estimator, *objective.model, *objective.trajectories, [](int, int) {});
  return std::isfinite(mean) ? mean : std::numeric_limits<double>::infinity();
}

double Evaluate(unsigned dims, const double* x, double* /*grad*/, void* data) {
  auto& objective = *static_cast<Objective*>(data);
  const double mean = MeanTraceAt(objective, x);
  ++objective.evaluations;
  // Tracked on the mean itself (not its log), so the returned gain is never worse than the start.
  if (mean < objective.best_mean) {
    objective.best_mean = mean;
    objective.best_x.assign(x, x + dims);
  }
  return Score(mean);
}

}  // namespace

double MeanSbmTrace(const SystemModel& model, const std::vector<Trajectory>& trajectories,
                    const Mat* gain, double eta) {
  CheckTrajectories(model, trajectories);
  SbmOptions options;
  options.eta = eta;
  if (gain != nullptr) {
    if (gain->rows() != model.state_dim() || gain->cols() != model.obs_dim()) {
      throw std::invalid_argument("MeanSbmTrace: the gain must be state_dim x obs_dim");
    }
    options.fixed_gain = true;
    options.gain = *gain;
  }
  SbmEstimator estimator(model, options);
  return RunAll(estimator, model, trajectories, [](int, int) {});
}

GainFitResult FitGain(const SystemModel& model, const std::vector<Trajectory>& trajectories,
                      const GainFitOptions& options) {
  CheckTrajectories(model, trajectories);
  if (!(options.eta >= 0 && options.eta < 1)) {
    throw std::invalid_argument(fmt::format("FitGain: eta = {} outside [0, 1)", options.eta));
  }
  if (options.max_evaluations < 1) throw std::invalid_argument("FitGain: max_evaluations < 1");
  if (!(options.xtol_rel >= 0)) throw std::invalid_argument("FitGain: xtol_rel < 0");
  const int n = model.state_dim();
  const int p = model.obs_dim();

  GainFitResult result;
  result.eta = options.eta;

  // Starting points: averages of the per-step optimal gains of the same eta.
  Mat mean_all = Mat::Zero(n, p);
  Mat mean_late = Mat::Zero(n, p);
  long long all = 0, late = 0;
  {
    SbmOptions optimal;
    optimal.eta = options.eta;
    SbmEstimator estimator(model, optimal);
    result.optimal_objective = RunAll(estimator, model, trajectories, [&](int t, int steps) {
      if (estimator.status() != StepStatus::kOk) return;
      mean_all += estimator.last_gain();
      ++all;
      if (2 * t >= steps) {
        mean_late += estimator.last_gain();
        ++late;
      }
    });
  }
  if (all > 0) mean_all /= static_cast<double>(all);
  if (late > 0) mean_late /= static_cast<double>(late);

  SbmOptions fixed;
  fixed.eta = options.eta;
  fixed.fixed_gain = true;
  fixed.gain = mean_all;
  SbmEstimator estimator(model, fixed);
  Objective objective;
  objective.model = &model;
  objective.trajectories = &trajectories;
  objective.estimator = &estimator;
  objective.gain = Mat::Zero(n, p);

  const unsigned dims = static_cast<unsigned>(n * p);
  const auto row_major = [&](const Mat& m) {
    std::vector<double> x(dims);
    for (unsigned i = 0; i < dims; ++i) {
      x[i] = m(static_cast<Eigen::Index>(i / p), static_cast<Eigen::Index>(i % p));
    }
    return x;
  };
  const double mean_all_trace = MeanTraceAt(objective, row_major(mean_all).data());
  const double mean_late_trace = MeanTraceAt(objective, row_major(mean_late).data());
  const bool late_better = mean_late_trace < mean_all_trace;
  result.initial_gain = late_better ? mean_late : mean_all;
  result.initial_objective = late_better ? mean_late_trace : mean_all_trace;
  std::vector<double> x = row_major(result.initial_gain);
  objective.best_mean = result.initial_objective;
  objective.best_x = x;

  const double scale = std::max(kMinGainScale, result.initial_gain.cwiseAbs().maxCoeff());
  std::vector<double> lower(dims), upper(dims);
  for (unsigned i = 0; i < dims; ++i) {
    lower[i] = x[i] - kBoundSpan * scale;
    upper[i] = x[i] + kBoundSpan * scale;
  }

  nlopt::srand(options.seed);
  const nlopt::algorithm algorithm = dims >= 2 ? nlopt::LN_BOBYQA : nlopt::LN_SBPLX;
  nlopt::opt opt(algorithm, dims);
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(Evaluate, &objective);
  opt.set_maxeval(options.max_evaluations);
  opt.set_xtol_rel(options.xtol_rel);
  opt.set_ftol_abs(kFtolAbs);
  opt.set_initial_step(kInitialStep * scale);
  result.algorithm = nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(algorithm));
  double minimum = 0;
  try {
    const nlopt::result status = opt.optimize(x, minimum);
    result.termination = nlopt_result_to_string(static_cast<nlopt_result>(status));
  } catch (const nlopt::roundoff_limited&) {
    result.termination = "ROUNDOFF_LIMITED";  // the best point so far is still valid
  } catch (const std::runtime_error& e) {
    result.termination = std::string("FAILURE: ") + e.what();
  }
  result.evaluations = objective.evaluations;
  result.gain.resize(n, p);
  for (unsigned i = 0; i < dims; ++i) {
    result.gain(static_cast<Eigen::Index>(i / p), static_cast<Eigen::Index>(i % p)) =
        objective.best_x[i];
  }
  // The mean trace of the returned gain, recomputed (deterministic: equal to the tracked best).
  result.objective = MeanTraceAt(objective, objective.best_x.data());
  return result;
}

}  // namespace bb

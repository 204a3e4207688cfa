#include "bb/verify/falsify.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>
#include <stdexcept>

#include "bb/core/random.h"

namespace bb {
namespace {

// Local polish: the first initial step of subplex, as a fraction of the cube's half-width (large
// enough to jump from an interior point to a face in one move), the factor it shrinks by after a
// run that improved nothing, and the step below which the local phase gives up and hands the rest
// of the budget to a new global round.
constexpr double kFirstStep = 0.5;
constexpr double kStepShrink = 0.25;
constexpr double kSmallestStep = 1e-4;
// Subplex stops when a step moves the point by less than this (in cube units; ~1e-10 of the
// cube's width, below any effect on a distance computed to ~1e-12) or improves the value by less
// than a relative 1e-13 (a few hundred ulps of a value near 1).
constexpr double kXTolAbs = 1e-10;
constexpr double kFTolRel = 1e-13;
// CRS2 population: NLopt's default 10 (d + 1), but at most a quarter of the phase's budget so that
// the evolution gets evaluations too, and never below the d + 1 the method needs.
constexpr int kPopulationPerDim = 10;

// Owns the budget and the best point; every objective call goes through Evaluate.
class Tracker {
 public:
  Tracker(int dim, const CubeObjective& f, const CubeSearchOptions& options)
      : dim_(dim), f_(f), options_(options) {}

  bool done() const { return stop_ || result_.evaluations >= options_.budget; }
  int remaining() const { return options_.budget - result_.evaluations; }
  CubeSearchResult& result() { return result_; }
  void RethrowIfFailed() const {
    if (error_) std::rethrow_exception(error_);
  }

  // The objective at z (in the cube), as NLopt should see it: NaN and -infinity become -HUGE_VAL
  // (the worst value), so NLopt never compares NaN. Returns -HUGE_VAL without calling f once the
  // search is done.
  double Evaluate(const VecRef& z) {
    if (done()) return -HUGE_VAL;
    double value = 0;
    try {
      value = f_(z);
    } catch (...) {
      error_ = std::current_exception();
      stop_ = true;
      return -HUGE_VAL;
    }
    const int index = result_.evaluations++;
    if (std::isnan(value)) {
      ++result_.nan_evaluations;
      return -HUGE_VAL;
    }
    if (value > result_.value) {
      result_.value = value;
      result_.point = z;
      result_.best_evaluation = index;
    }
    if (value == HUGE_VAL || value > options_.stop_above) {
      result_.stopped_early = true;
      stop_ = true;
    }
    return value;
  }

  int dim() const { return dim_; }

 private:
  int dim_;
  const CubeObjective& f_;
  const CubeSearchOptions& options_;
  CubeSearchResult result_;
  bool stop_ = false;
  std::exception_ptr error_;
};

struct NloptData {
  Tracker* tracker;
  nlopt::opt* opt;
};

double NloptObjective(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* d = static_cast<NloptData*>(data);
  // Subplex may step a hair outside the bounds in round-off; the objective's domain is the cube.
  Vec z = Eigen::Map<const Vec>(x, static_cast<Eigen::Index>(n)).cwiseMax(-1.0).cwiseMin(1.0);
  const double value = d->tracker->Evaluate(z);
  if (d->tracker->done()) d->opt->force_stop();
  return value;
}

// Runs `opt` from x0 (in the cube) with at most `evaluations` calls; the tracker records the best.
void RunNlopt(nlopt::opt& opt, Tracker& tracker, const Vec& x0, int evaluations,
              std::uint64_t seed) {
  NloptData data{&tracker, &opt};
  const auto d = static_cast<unsigned>(tracker.dim());
  opt.set_lower_bounds(std::vector<double>(d, -1.0));
  opt.set_upper_bounds(std::vector<double>(d, 1.0));
  opt.set_max_objective(&NloptObjective, &data);
  opt.set_maxeval(evaluations);
  std::vector<double> x(x0.data(), x0.data() + x0.size());
  double value = 0;
  // NLopt's random generator is thread-local (Debian builds it so); seeding it right before the
  // run makes the run a function of the seed alone.
  nlopt::srand(static_cast<unsigned long>(seed));
  try {
    opt.optimize(x, value);
  } catch (const nlopt::forced_stop&) {
    // The budget ran out or the value passed stop_above: the tracker has the result.
  } catch (const nlopt::roundoff_limited&) {
    // Converged as far as double precision allows: the tracker has the best point.
  }
}

Vec Clamped(const Vec& z) { return z.cwiseMax(-1.0).cwiseMin(1.0); }

double RandomSign(Rng& rng) { return Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0; }

// One extreme point of the cube (CubeSearchOptions::vertex_fraction) into z.
void DrawExtremePoint(Rng& rng, const std::vector<int>& blocks, Vec& z) {
  if (Uniform(rng, 0.0, 1.0) < 0.5) {
    for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = RandomSign(rng);
    return;
  }
  Eigen::Index first = 0;
  for (const int size : blocks) {
    auto block = z.segment(first, size);
    first += size;
    const int pattern = std::min(3, static_cast<int>(Uniform(rng, 0.0, 4.0)));
    switch (pattern) {
      case 0:  // a vertex of the block
        for (int i = 0; i < size; ++i) block(i) = RandomSign(rng);
        break;
      case 1: {  // the end of one semi-axis
        block.setZero();
        const int axis = std::min(size - 1, static_cast<int>(Uniform(rng, 0.0, size)));
        block(axis) = RandomSign(rng);
        break;
      }
      default:  // a face or edge: a random subset at +-1, the rest 0 (centre) or uniform (point)
        for (int i = 0; i < size; ++i) {
          if (Uniform(rng, 0.0, 1.0) < 0.5) {
            block(i) = RandomSign(rng);
          } else {
            block(i) = pattern == 2 ? 0.0 : Uniform(rng, -1.0, 1.0);
          }
        }
        break;
    }
  }
}

}  // namespace

std::string ValidateCubeSearchOptions(const CubeSearchOptions& options, int dim) {
  if (dim < 1) return fmt::format("dimension {} (must be >= 1)", dim);
  if (options.budget < 1) return fmt::format("budget {} (must be >= 1)", options.budget);
  if (!(options.vertex_fraction >= 0 && options.vertex_fraction <= 1)) {
    return fmt::format("vertex_fraction {} (must be in [0, 1])", options.vertex_fraction);
  }
  if (!(options.global_fraction >= 0 && options.global_fraction <= 1)) {
    return fmt::format("global_fraction {} (must be in [0, 1])", options.global_fraction);
  }
  if (std::isnan(options.stop_above)) return "stop_above is NaN";
  if (!options.blocks.empty()) {
    long total = 0;
    for (const int size : options.blocks) {
      if (size < 1) return fmt::format("a block of size {} (must be >= 1)", size);
      total += size;
    }
    if (total != dim) return fmt::format("blocks sum to {}, the cube has {}", total, dim);
  }
  for (std::size_t i = 0; i < options.starts.size(); ++i) {
    const Vec& s = options.starts[i];
    if (s.size() != dim) {
      return fmt::format("starts[{}] has {} entries, the cube {}", i, s.size(), dim);
    }
    if (!s.allFinite()) return fmt::format("starts[{}] is not finite", i);
  }
  return {};
}

CubeSearchResult MaximizeOnCube(int dim, const CubeObjective& f, const CubeSearchOptions& options) {
  const std::string problem = ValidateCubeSearchOptions(options, dim);
  if (!problem.empty()) throw std::invalid_argument("MaximizeOnCube: " + problem);
  if (!f) throw std::invalid_argument("MaximizeOnCube: no objective");
  Tracker tracker(dim, f, options);
  CubeSearchResult& result = tracker.result();

  for (const Vec& start : options.starts) {
    if (tracker.done()) break;
    tracker.Evaluate(Clamped(start));
  }
  result.start_value = result.value;
  tracker.RethrowIfFailed();

  // Streams per phase and round: reproducible for the seed, independent of each other.
  std::uint64_t round = 0;
  auto round_seed = [&] { return MakeRng(options.seed, {StableHash("cube-search"), round++})(); };
  const Vec centre = Vec::Zero(dim);
  auto best_or_centre = [&]() -> Vec { return result.point.size() == dim ? result.point : centre; };

  const auto global_round = [&](int evaluations) {
    const int population =
        std::max(dim + 1, std::min(kPopulationPerDim * (dim + 1), evaluations / 4));
    if (evaluations < population + 1) return false;
    nlopt::opt opt(nlopt::GN_CRS2_LM, static_cast<unsigned>(dim));
    opt.set_population(static_cast<unsigned>(population));
    RunNlopt(opt, tracker, best_or_centre(), evaluations, round_seed());
    return true;
  };

  {
    Rng rng = MakeRng(options.seed, {StableHash("cube-search/extreme-points")});
    const std::vector<int> blocks = options.blocks.empty() ? std::vector<int>{dim} : options.blocks;
    const int points = static_cast<int>(options.vertex_fraction * tracker.remaining());
    Vec z(dim);
    for (int k = 0; k < points && !tracker.done(); ++k) {
      DrawExtremePoint(rng, blocks, z);
      tracker.Evaluate(z);
    }
    tracker.RethrowIfFailed();
  }
  if (!tracker.done()) {
    global_round(static_cast<int>(options.global_fraction * tracker.remaining()));
  }
  double step = kFirstStep;
  while (!tracker.done()) {
    tracker.RethrowIfFailed();
    const int before = result.evaluations;
    const double best_before = result.value;
    nlopt::opt opt(nlopt::LN_SBPLX, static_cast<unsigned>(dim));
    opt.set_initial_step(step);
    opt.set_xtol_abs(kXTolAbs);
    opt.set_ftol_rel(kFTolRel);
    RunNlopt(opt, tracker, best_or_centre(), tracker.remaining(), round_seed());
    if (result.value > best_before) continue;  // same step from the new best point
    step *= kStepShrink;
    if (step < kSmallestStep) {
      // Stuck: spend part of what is left on a new global round, then polish again.
      global_round(static_cast<int>(options.global_fraction * tracker.remaining()));
      step = kFirstStep;
    }
    if (result.evaluations == before) break;  // nothing could run (a tiny remainder)
  }
  tracker.RethrowIfFailed();
  return result;
}

}  // namespace bb

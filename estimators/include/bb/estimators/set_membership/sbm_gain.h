// Constant sbm gains: the `gain_matrix` text form, the gain file (YAML, docs/file-formats.md) and
// learning one gain from training trajectories with NLopt (docs/estimators/sbm.md).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/system_model.h"
#include "bb/core/trajectory.h"

namespace bb {

// "0.5,0.1;0.2,0.3": rows separated by ';', entries by ',' (spaces allowed), row-major, exactly
// rows x cols finite numbers. Throws InputError(where, ...) naming the row and entry otherwise.
Mat ParseGainMatrix(const std::string& text, int rows, int cols, const std::string& where);

// Where a learned gain came from (all of it is written by `beliefbench fit-gain`).
struct GainTraining {
  std::string generator;  // "beliefbench 0.1.0 fit-gain"
  std::string scenario;
  std::map<std::string, std::string> scenario_params;  // canonical values, defaults included
  std::string noise;
  std::map<std::string, std::string> noise_params;
  double missing_probability = 0;
  int trials = 0;
  int steps = 0;
  std::uint64_t seed = 0;
  std::string algorithm;  // NLopt algorithm name, "LN_BOBYQA"
  int max_evaluations = 0;
  int evaluations = 0;           // objective evaluations used
  double initial_objective = 0;  // mean trace at the starting gain
  double objective = 0;          // mean trace at the learned gain
  double optimal_objective = 0;  // mean trace of gain: optimal (same eta) on the same data
};

// The content of a gain file.
struct GainFile {
  Mat gain;                              // K, n x p
  double eta = 0;                        // 0 (kSbmOptimalEta): per-step optimal; else (0, 1)
  std::optional<GainTraining> training;  // present for learned gains
};

// YAML text of a gain file. Numbers are written in the shortest form that reads back to the same
// double, so Format then Parse is bit-exact. Throws std::invalid_argument for an empty or
// non-finite gain or an eta outside [0, 1).
std::string FormatGainFile(const GainFile& file);
// Strict reader: the keys format, version, state_dim, obs_dim, eta, gain and an optional
// training map, nothing else; every number finite; gain has state_dim rows of obs_dim entries.
// Throws InputError("<where>: <key>[: row i, entry j]", ...) on anything else.
GainFile ParseGainFile(const std::string& text, const std::string& where);
// ParseGainFile on the file's content; InputError(path, ...) when it cannot be read.
GainFile ReadGainFile(const std::string& path);

// Settings of FitGain.
struct GainFitOptions {
  // eta of the sbm update during training (and in the file): kSbmOptimalEta = per-step optimal.
  double eta = 0;
  // NLopt budget: at most this many evaluations of the objective (each one sbm run over every
  // training trajectory). 400 lets BOBYQA converge on gains of up to ~20 entries (it needs 2 d + 1
  // evaluations to build its first model in d = n p dimensions).
  int max_evaluations = 400;
  // Relative tolerance on the gain entries at which NLopt stops before the budget.
  double xtol_rel = 1e-6;
  // Seed of NLopt's random stream (nlopt::srand), for reproducibility; the algorithms used are
  // deterministic, so the result depends on the data and the settings only.
  std::uint64_t seed = 1;
};

struct GainFitResult {
  Mat gain;                      // learned K, n x p
  double eta = 0;                // as in the options
  Mat initial_gain;              // the starting point (see FitGain)
  double initial_objective = 0;  // mean trace at initial_gain
  double objective = 0;          // mean trace at gain (<= initial_objective)
  double optimal_objective = 0;  // mean trace of the per-step optimal gain on the same data
  int evaluations = 0;
  std::string algorithm;    // "LN_BOBYQA" (d >= 2) or "LN_SBPLX" (d = 1)
  std::string termination;  // NLopt's result, e.g. "XTOL_REACHED", "MAXEVAL_REACHED"
};

// Fits ONE constant gain K (n x p) for sbm with the given eta, minimising the mean trace of the
// belief set over every step of every training trajectory (the records of the trial loop: the set
// after the update at each t, initial set = model.initial_set()). Derivative-free: NLopt
// LN_BOBYQA over the n p entries (LN_SBPLX when n p = 1), started from the better of two averages
// of the per-step optimal gains (over all steps, over the second half of each trajectory), with
// an initial step of 0.1 s and bounds of +-10 s around the start, s = max(max_ij |K0_ij|, 1e-3).
// It stops at the budget, at a relative change of options.xtol_rel in the gain or at an absolute
// change of 1e-12 in the objective. The log of the mean trace is minimised (same minimiser,
// better scaled when a bad gain makes the sets grow geometrically); a gain whose run overflows
// scores worse than every finite one. The result is the best gain evaluated, so
// objective <= initial_objective. Deterministic. Throws std::invalid_argument for no
// trajectories, trajectories that do not match the model, or options out of range.
GainFitResult FitGain(const SystemModel& model, const std::vector<Trajectory>& trajectories,
                      const GainFitOptions& options = {});

// The mean trace of sbm with the fixed gain K (or the per-step optimal gain when `gain` is null)
// over the trajectories, as FitGain scores it. For tests and reports.
double MeanSbmTrace(const SystemModel& model, const std::vector<Trajectory>& trajectories,
                    const Mat* gain, double eta);

}  // namespace bb

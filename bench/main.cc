// bb_bench's main: runs the benchmarks as usual, then prints the speed targets as ratios of
// benchmarks measured in this same run (the machines are shared and noisy; a ratio of two
// interleaved measurements is far more stable than an absolute time). Exit status 1 when a target
// is missed and --bb_enforce is given, so CI can gate on it.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace {

// Forwards to the console reporter and keeps the CPU time (ns) per iteration of every run.
class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& run : runs) {
      if (run.run_type != Run::RT_Iteration || run.error_occurred) continue;
      cpu_ns_.emplace_back(run.benchmark_name(), run.GetAdjustedCPUTime());  // unit: ns
      for (const auto& [counter, value] : run.counters) {
        counters_.emplace_back(run.benchmark_name() + ":" + counter, value.value);
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // In the order the benchmarks ran (registration order: by size).
  const std::vector<std::pair<std::string, double>>& cpu_ns() const { return cpu_ns_; }
  // "benchmark name:counter" -> the counter's final value (rates already divided by the time).
  const std::vector<std::pair<std::string, double>>& counters() const { return counters_; }

 private:
  std::vector<std::pair<std::string, double>> cpu_ns_;
  std::vector<std::pair<std::string, double>> counters_;
};

struct RatioTarget {
  std::string numerator;    // benchmark family prefix, e.g. "step/sm-ellipsoid"
  std::string denominator;  // e.g. "step/kf"
  double max_ratio;
  // The denominator's time is multiplied by this (pf: 1000 particles against 1000 times one
  // particle's propagate-and-weigh).
  double denominator_scale = 1.0;
  // When set, the target binds only at this argument suffix ("/n:4"); the other sizes are printed
  // for information.
  std::string only_at;
  // When set, the line is headed by this label rather than by the numerator's name (a pair of
  // single benchmarks without arguments).
  std::string label;
};

// The speed targets, with their reasons in docs/benchmarks.md.
const std::vector<RatioTarget> kTargets = {
    // Against kf's dynamic-size instance: sm-ellipsoid and ukf have no fixed-size path, and
    // step/kf at n = 2 and 4 runs one (kf / reference-kf below covers it).
    {"step/sm-ellipsoid", "step/kf-dynamic", 3.0, 1.0, "", ""},
    {"step/ukf", "step/kf-dynamic", 4.0, 1.0, "", ""},
    {"pendulum/sm-ellipsoid", "pendulum/ekf", 4.0, 1.0, "", ""},
    // It binds at n = 4. At larger n progressive correction runs more stages per update
    // (an informative update), so the ratio grows by design (docs/estimators/pf.md).
    {"pf/particles:1000", "pf/one-particle", 10.0, 1000.0, "/n:4", ""},
    // The closed loop's own work (task, record, features, policy, bookkeeping) should cost no
    // more than the estimator step it wraps.
    {"loop/mountain-hike/sm-ellipsoid/greedy", "loop/mountain-hike/sm-ellipsoid/estimator-only",
     2.0, 1.0, "", "loop / estimator-only"},
    // kf on the 4-state constant-velocity model against a hand-written fixed-size Eigen filter:
    // the Estimator interface, the belief it publishes and the Joseph form cost at most 30%.
    {"constant-velocity/kf", "constant-velocity/reference-kf", 1.3, 1.0, "", "kf / reference-kf"},
    // The guaranteed filter and the unscented one against the same reference: a set update that
    // searches its optimal lambda per strip, and 2n + 1 sigma points, at a small multiple of it.
    {"constant-velocity/sm-ellipsoid", "constant-velocity/reference-kf", 2.5, 1.0, "",
     "sm-ellipsoid / reference-kf"},
    {"constant-velocity/ukf", "constant-velocity/reference-kf", 3.0, 1.0, "", "ukf / reference-kf"},
    // kf's dynamic-size instance at n = 64 against a plain Eigen::MatrixXd filter of the same
    // update: there the O(n^3) products dominate, so kf's interface and workspaces must cost
    // almost nothing (10 %).
    {"dense/kf", "dense/reference-kf", 1.1, 1.0, "", ""},
    // The open-loop trial loop (simulation, records, aggregation, timing) around sm-ellipsoid's
    // step on the default suite's constant-velocity cells.
    {"trial-loop/constant-velocity/sm-ellipsoid/whole",
     "trial-loop/constant-velocity/sm-ellipsoid/estimator", 1.5, 1.0, "", "trial loop / estimator"},
};

// Prints every numerator/denominator pair that share the same argument suffix ("/n:8"; none for a
// numerator that is a single benchmark).
int ReportRatios(const std::vector<std::pair<std::string, double>>& ns) {
  int missed = 0;
  std::printf("\nSpeed targets (ratios of CPU time measured in this run):\n");
  for (const RatioTarget& target : kTargets) {
    for (const auto& [name, num_ns] : ns) {
      if (name != target.numerator && name.rfind(target.numerator + "/", 0) != 0) continue;
      const std::string suffix = name.substr(target.numerator.size());
      const std::string den_name = target.denominator + suffix;
      auto den =
          std::find_if(ns.begin(), ns.end(), [&](const auto& e) { return e.first == den_name; });
      if (den == ns.end() || den->second <= 0) continue;
      const double ratio = num_ns / (target.denominator_scale * den->second);
      const bool binding = target.only_at.empty() || suffix == target.only_at;
      const bool ok = ratio <= target.max_ratio;
      missed += ok || !binding ? 0 : 1;
      const std::string scale =
          target.denominator_scale == 1.0 ? "" : fmt::format("{:g} x ", target.denominator_scale);
      const std::string& head = target.label.empty() ? name : target.label;
      std::printf("  %-40s %8.2fx  (target <= %.1fx vs %s%s)  %s\n", head.c_str(), ratio,
                  target.max_ratio, scale.c_str(), den_name.c_str(),
                  !binding ? "(information only)"
                  : ok     ? "ok"
                           : "MISSED");
    }
  }
  return missed;
}

// PPO's targets: an absolute training throughput (the one target that is not a ratio: it states
// what a user can expect per core, docs/benchmarks.md) and the update's flop rate as a share of a
// plain Eigen product of its shape, both from this run.
constexpr double kMinPpoStepsPerSecond = 10000;

int ReportPpo(const std::vector<std::pair<std::string, double>>& counters) {
  // By benchmark name and counter; the name may carry a suffix ("/min_time:3.000").
  const auto find = [&](const std::string& benchmark, const std::string& counter) -> const double* {
    for (const auto& [name, value] : counters) {
      const bool named =
          name.rfind(benchmark, 0) == 0 && name.size() > counter.size() &&
          name.compare(name.size() - counter.size() - 1, std::string::npos, ":" + counter) == 0;
      if (named) return &value;
    }
    return nullptr;
  };
  const double* rate = find("ppo/mountain-hike/sm-ellipsoid", "env_steps_per_s");
  if (rate == nullptr) return 0;
  const bool ok = *rate >= kMinPpoStepsPerSecond;
  std::printf("  %-40s %8.0f   (target >= %.0f env steps/s per core)  %s\n",
              "ppo/mountain-hike/sm-ellipsoid", *rate, kMinPpoStepsPerSecond, ok ? "ok" : "MISSED");
  const double* update = find("ppo/mountain-hike/sm-ellipsoid", "update_gflops");
  const double* gemm = find("ppo/reference-gemm", "gflops");
  if (update != nullptr && gemm != nullptr && *gemm > 0) {
    std::printf(
        "  %-40s %8.2fx  (%.2f of %.2f GFLOP/s of ppo/reference-gemm)  (information only)\n",
        "ppo update / reference-gemm", *update / *gemm, *update, *gemm);
  }
  return ok ? 0 : 1;
}

// The trial loop's absolute target (steps per CPU second of a whole trial, what a user can
// expect per core from `beliefbench run`), and the split of a step between the loop's pieces
// (bench/trial_loop_bench.cc), printed for information.
constexpr double kMinTrialLoopStepsPerSecond = 3e6;

int ReportTrialLoop(const std::vector<std::pair<std::string, double>>& ns,
                    const std::vector<std::pair<std::string, double>>& counters) {
  const std::string prefix = "trial-loop/constant-velocity/sm-ellipsoid/";
  const auto find = [](const std::vector<std::pair<std::string, double>>& list,
                       const std::string& name) -> const double* {
    for (const auto& [key, value] : list) {
      if (key == name) return &value;
    }
    return nullptr;
  };
  const double* rate = find(counters, prefix + "whole:steps_per_s");
  if (rate == nullptr) return 0;
  const bool ok = *rate >= kMinTrialLoopStepsPerSecond;
  std::printf("  %-40s %8.3g   (target >= %.3g steps/s per core)  %s\n", "trial loop steps/s",
              *rate, kMinTrialLoopStepsPerSecond, ok ? "ok" : "MISSED");
  const double* whole = find(ns, prefix + "whole");
  const double* estimator = find(ns, prefix + "estimator");
  if (whole == nullptr || estimator == nullptr || *whole <= 0) return ok ? 0 : 1;
  std::printf("  %-40s %8.1f ns per step, the estimator %.1f ns  (information only)\n",
              "trial loop's own work (whole - estimator)", *whole - *estimator, *estimator);
  double pieces = 0;
  for (const char* piece : {"simulate", "setup", "estimator", "check", "aggregate", "timing"}) {
    const double* piece_ns = find(ns, prefix + piece);
    if (piece_ns == nullptr) continue;
    pieces += *piece_ns;
    std::printf("    %-38s %8.1f ns per step (%4.1f %% of the whole)\n", piece, *piece_ns,
                100 * *piece_ns / *whole);
  }
  std::printf("    %-38s %8.1f ns per step (the whole: %.1f ns)\n", "sum of the pieces", pieces,
              *whole);
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  bool enforce = false;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--bb_enforce") == 0) {
      enforce = true;
    } else {
      args.push_back(argv[i]);
    }
  }
  int count = static_cast<int>(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const int missed = ReportRatios(reporter.cpu_ns()) + ReportPpo(reporter.counters()) +
                     ReportTrialLoop(reporter.cpu_ns(), reporter.counters());
  return enforce && missed > 0 ? 1 : 0;
}

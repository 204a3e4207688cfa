// Closed-loop suites: the schema (tasks, policies, the keys that belong to one kind of suite),
// validation of every cell, and the runner (determinism across thread counts, common random
// numbers, the guaranteed estimators' containment, the report).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <regex>
#include <string>

#include "bb/core/error.h"
#include "bb/reports/closed_loop_table.h"
#include "bb/reports/csv_report.h"
#include "bb/reports/json_report.h"
#include "bb/suites/closed_loop.h"
#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/runner.h"
#include "bb/suites/suite_file.h"
#include "bb/suites/suite_report.h"
#include "bb/suites/validate.h"

namespace bb {
namespace {

constexpr const char* kSuite = R"(
name: loop
seed: 3
trials: 6
tasks:
  - {name: hike, type: mountain-hike, params: {horizon: 12, distractors: 4}, noise: boundary}
  - {name: nav, type: safe-nav, params: {horizon: 40}, noise: uniform}
estimators:
  - type: sm-ellipsoid
  - type: kf
  - type: none
policies:
  - type: random
  - type: greedy
  - {type: greedy, shield: {grid: 9}, tasks: [nav], estimators: [sm-ellipsoid]}
)";

Suite Parsed(const std::string& text = kSuite) {
  Suite suite = ParseSuite(text, "suite.yaml");
  ValidateSuite(suite);
  return suite;
}

// The error for kSuite with `from` replaced by `to`, its position stripped.
std::string ErrorOf(const std::string& from, const std::string& to) {
  std::string text = kSuite;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    Parsed(text);
  } catch (const InputError& e) {
    return std::regex_replace(e.what(), std::regex("suite\\.yaml:[0-9]+:[0-9]+"), "suite.yaml");
  }
  return "(no error)";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ClosedLoopSuiteFile, ParsesTasksPoliciesAndFilters) {
  const Suite suite = Parsed();
  ASSERT_EQ(suite.tasks.size(), 2U);
  EXPECT_EQ(suite.tasks[1].name, "nav");
  EXPECT_EQ(suite.tasks[0].noise, "boundary");
  EXPECT_EQ(suite.tasks[0].params.at("distractors"), "4");
  ASSERT_EQ(suite.estimators.size(), 3U);
  EXPECT_EQ(suite.estimators[2].name, "observation");  // type none, labelled after its input
  ASSERT_EQ(suite.policies.size(), 3U);
  EXPECT_EQ(suite.policies[2].name, "greedy+shield");
  EXPECT_TRUE(suite.policies[2].shield);
  EXPECT_EQ(suite.policies[2].shield_params.at("grid"), "9");
  EXPECT_EQ(suite.policies[2].tasks, std::vector<std::string>{"nav"});
  // 2 tasks x 3 estimators x 2 policies, and the shield once.
  const std::vector<ClosedLoopCellSpec> cells = ExpandClosedLoopCells(suite);
  ASSERT_EQ(cells.size(), 13U);
  EXPECT_EQ(cells.back().task, 1);
  EXPECT_EQ(cells[6 + 2].policy, 2);  // nav: sm-ellipsoid random, greedy, greedy+shield
}

TEST(ClosedLoopSuiteFile, KeysOfTheWrongKindOfSuite) {
  EXPECT_EQ(ErrorOf("trials: 6", "trials: 6\nsteps: 10"),
            "suite.yaml: steps: a closed-loop suite runs each task to its own horizon (set it per "
            "task with params: {horizon: N}); remove steps");
  EXPECT_EQ(
      ErrorOf("trials: 6", "trials: 6\nscenarios: [{type: constant-velocity, noise: uniform}]"),
      "suite.yaml: tasks: a suite has scenarios (open loop) or tasks (closed loop), not "
      "both; split it into two suites");
  EXPECT_TRUE(Contains(ErrorOf("policies:\n  - type: random\n  - type: greedy\n  - {type: greedy, "
                               "shield: {grid: 9}, tasks: [nav], estimators: [sm-ellipsoid]}",
                               ""),
                       "suite.yaml: policies: missing (required with tasks)"));
  EXPECT_EQ(ErrorOf("shield: {grid: 9}", "shield: yes"),
            "suite.yaml: policies[2].shield: expected true or false, got 'yes'");
  EXPECT_TRUE(Contains(ErrorOf("tasks: [nav]", "tasks: [navv]"),
                       "suite.yaml: policies[2].tasks[0]: no task entry is labelled 'navv'"));
  EXPECT_TRUE(Contains(ErrorOf("noise: uniform}", "noise: uniform, missing_probability: 0.1}"),
                       "suite.yaml: tasks[1].missing_probability: unknown key"));
}

TEST(ClosedLoopSuiteFile, PolicyLabelsAreUniqueWithinATaskAndEstimator) {
  const std::string shielded =
      "{type: greedy, shield: {grid: 9}, tasks: [nav], estimators: "
      "[sm-ellipsoid]}";
  // The same label behind two estimators (one trained policy per estimator) is two rows.
  const std::string apart =
      "{name: mine, type: greedy, estimators: [kf]}\n  - {name: mine, "
      "type: random, estimators: [sm-ellipsoid]}";
  EXPECT_EQ(ErrorOf(shielded, apart), "(no error)");
  // Where both run with the same task and estimator, the table could not tell them apart.
  const std::string clash =
      "{name: mine, type: greedy, estimators: [kf]}\n  - {name: mine, "
      "type: random, tasks: [nav]}";
  EXPECT_TRUE(Contains(ErrorOf(shielded, clash),
                       "suite.yaml: policies[3]: another policy entry is also named 'mine' and "
                       "runs with the same task and estimator"));
  EXPECT_TRUE(Contains(ErrorOf("  - type: greedy\n", "  - type: random\n"),
                       "another policy entry is also named 'random'"));
}

TEST(ClosedLoopSuiteFile, OpenLoopSuitesRefuseClosedLoopKeys) {
  const std::string open = R"(
name: open
seed: 1
trials: 2
steps: 5
scenarios: [{type: constant-velocity, noise: uniform}]
estimators: [{type: kf}]
)";
  const auto error = [&](const std::string& extra) {
    try {
      Parsed(open + extra);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error(""), "(no error)");
  EXPECT_TRUE(Contains(error("policies: [{type: greedy}]"),
                       "policies: policies act on tasks (closed loop)"));
  std::string none = open;
  none.replace(none.find("{type: kf}"), 10, "{type: none}");
  try {
    Parsed(none);
    ADD_FAILURE() << "estimator none in an open-loop suite";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(),
                         "estimators[0].type: estimator none (the raw-observation "
                         "baseline) runs only in a closed-loop suite"))
        << e.what();
  }
}

TEST(ClosedLoopSuiteValidate, NamesTheEntryOfABadCell) {
  EXPECT_TRUE(Contains(ErrorOf("type: random", "type: randomm"), "policies[0]: "));
  EXPECT_TRUE(Contains(ErrorOf("type: safe-nav", "type: safe-navv"), "tasks[1]"));
  EXPECT_TRUE(Contains(ErrorOf("horizon: 40}", "horizon: 40, flicker: 2}"), "flicker"));
  EXPECT_TRUE(Contains(ErrorOf("estimators: [sm-ellipsoid]", "estimators: [observation]"),
                       "policies[2].shield: the shield predicts from the estimator's belief set, "
                       "and estimator observation has none"));
  EXPECT_TRUE(Contains(ErrorOf("type: none", "type: none\n    params: {confidence: 0.9}"),
                       "estimators[2].params: estimator none has no parameters"));
  EXPECT_TRUE(Contains(ErrorOf("shield: {grid: 9}", "shield: {gird: 9}"), "gird"));
}

// Every cell is handed over once, in table order, with the figures the run returns.
TEST(ClosedLoopSuiteRun, ReportsEachCellWhenDone) {
  const Suite suite = Parsed();
  std::vector<ClosedLoopCellResult> reported;
  RunOptions options;
  options.threads = 2;
  options.on_closed_loop_cell_done = [&](const ClosedLoopCellResult& cell) {
    reported.push_back(cell);
  };
  const SuiteRun run = RunSuite(suite, options);
  ASSERT_EQ(reported.size(), run.closed_loop_cells.size());
  for (std::size_t c = 0; c < reported.size(); ++c) {
    EXPECT_EQ(reported[c].cell.task, run.closed_loop_cells[c].cell.task) << c;
    EXPECT_EQ(reported[c].cell.policy, run.closed_loop_cells[c].cell.policy) << c;
    EXPECT_EQ(reported[c].summary.policy, run.closed_loop_cells[c].summary.policy) << c;
    EXPECT_EQ(reported[c].summary.steps, run.closed_loop_cells[c].summary.steps) << c;
    EXPECT_EQ(reported[c].summary.return_mean, run.closed_loop_cells[c].summary.return_mean) << c;
  }
}

TEST(ClosedLoopSuiteRun, IdenticalForAnyThreadCount) {
  const Suite suite = Parsed();
  const SuiteRun one = RunSuite(suite, {.threads = 1});
  const SuiteRun three = RunSuite(suite, {.threads = 3});
  ASSERT_EQ(one.closed_loop_cells.size(), 13U);
  ASSERT_EQ(three.closed_loop_cells.size(), 13U);
  EXPECT_TRUE(one.cells.empty());
  for (std::size_t c = 0; c < one.closed_loop_cells.size(); ++c) {
    const ClosedLoopCellSummary& a = one.closed_loop_cells[c].summary;
    const ClosedLoopCellSummary& b = three.closed_loop_cells[c].summary;
    EXPECT_EQ(one.closed_loop_cells[c].error, "");
    EXPECT_EQ(a.episodes, 6);
    EXPECT_EQ(a.return_mean, b.return_mean) << c;
    EXPECT_EQ(a.return_std, b.return_std) << c;
    EXPECT_EQ(a.cost_mean, b.cost_mean) << c;
    EXPECT_EQ(a.shield_interventions, b.shield_interventions) << c;
    // Bitwise, so that two NaNs (no belief, no trace) compare equal.
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.containment.mean_trace),
              std::bit_cast<std::uint64_t>(b.containment.mean_trace))
        << c;
    EXPECT_EQ(a.containment.max_distance, b.containment.max_distance) << c;
  }
  // The same figures through the report's files.
  Report r1 = MakeSuiteReport(suite, one);
  Report r3 = MakeSuiteReport(suite, three);
  nlohmann::ordered_json j1 = ResultsJson(r1), j3 = ResultsJson(r3);
  for (auto* j : {&j1, &j3}) {
    j->erase("run");
    for (auto& cell : (*j)["closed_loop_cells"]) {
      for (const char* key : {"environment_ns", "estimator_ns", "policy_ns"}) cell.erase(key);
      if (!cell["containment"].is_null()) {
        cell["containment"].erase("ns_median");
        cell["containment"].erase("ns_p99");
      }
    }
  }
  EXPECT_EQ(j1.dump(), j3.dump());
}

// Resuming a closed-loop suite: the cells of a task entry given as resumed are taken as given and
// not reported again; the other task's cells come out as in a run that never stopped, with one
// trial row per episode.
TEST(ClosedLoopSuiteRun, ResumedTaskEntriesAreNotRunAgain) {
  const Suite suite = Parsed();
  const SuiteRun full = RunSuite(suite, {.threads = 2});
  ASSERT_EQ(full.closed_loop_cells.size(), 13U);
  RunOptions options;
  options.threads = 2;
  std::size_t hike_cells = 0;
  for (std::size_t c = 0; c < full.closed_loop_cells.size(); ++c) {
    if (full.closed_loop_cells[c].cell.task == 0) {
      options.resumed_closed_loop_cells[c] = full.closed_loop_cells[c];
      ++hike_cells;
    }
  }
  ASSERT_EQ(hike_cells, 6U);
  options.resumed_closed_loop_cells[0].summary.violation_steps = 12345;  // a marker
  std::size_t reported = 0;
  options.on_closed_loop_cell_done = [&](const ClosedLoopCellResult& cell) {
    EXPECT_EQ(cell.cell.task, 1);
    EXPECT_EQ(cell.records.trials.size(), 6U);
    ++reported;
  };
  const SuiteRun resumed = RunSuite(suite, options);
  ASSERT_EQ(resumed.closed_loop_cells.size(), 13U);
  EXPECT_EQ(reported, 7U);
  EXPECT_EQ(resumed.closed_loop_cells[0].summary.violation_steps, 12345);
  for (std::size_t c = 1; c < resumed.closed_loop_cells.size(); ++c) {
    const ClosedLoopCellSummary& a = resumed.closed_loop_cells[c].summary;
    const ClosedLoopCellSummary& b = full.closed_loop_cells[c].summary;
    EXPECT_EQ(a.return_mean, b.return_mean) << c;
    EXPECT_EQ(a.return_std, b.return_std) << c;
    EXPECT_EQ(a.violation_steps, b.violation_steps) << c;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.containment.mean_trace),
              std::bit_cast<std::uint64_t>(b.containment.mean_trace))
        << c;
  }
}

// Common random numbers: a policy whose actions do not read the belief (random) drives the same
// true trajectory under every estimator, so the returns agree exactly; and, the task being
// linear, the estimation error does not depend on the inputs, so sm-ellipsoid's containment
// figures agree across the policies too (up to rounding).
TEST(ClosedLoopSuiteRun, CommonRandomNumbersAcrossEstimatorsAndPolicies) {
  const Suite suite = Parsed();
  const SuiteRun run = RunSuite(suite, {.threads = 2});
  const auto cell = [&](int t, int e, int p) -> const ClosedLoopCellSummary& {
    for (const ClosedLoopCellResult& r : run.closed_loop_cells) {
      if (r.cell.task == t && r.cell.estimator == e && r.cell.policy == p) return r.summary;
    }
    throw std::logic_error("no such cell");
  };
  for (int t = 0; t < 2; ++t) {
    EXPECT_EQ(cell(t, 0, 0).return_mean, cell(t, 1, 0).return_mean);
    EXPECT_EQ(cell(t, 0, 0).return_mean, cell(t, 2, 0).return_mean);
    // Up to rounding: x + u and c + u round differently for different u.
    EXPECT_NEAR(cell(t, 0, 0).containment.max_distance, cell(t, 0, 1).containment.max_distance,
                1e-9);
    EXPECT_EQ(cell(t, 0, 0).containment.misses, cell(t, 0, 1).containment.misses);
    // Greedy reads the belief: the estimators steer differently.
    EXPECT_NE(cell(t, 0, 1).return_mean, cell(t, 1, 1).return_mean);
  }
}

TEST(ClosedLoopSuiteRun, GuaranteedEstimatorHoldsAndTheShieldKeepsOutOfHazards) {
  const Suite suite = Parsed();
  const SuiteRun run = RunSuite(suite, {.threads = 2});
  for (const ClosedLoopCellResult& r : run.closed_loop_cells) {
    if (r.cell.estimator == 0) {
      EXPECT_EQ(r.summary.containment.misses, 0);
      EXPECT_TRUE(r.summary.containment.guarantee_held);
      EXPECT_GT(r.summary.containment.steps, 0);
    }
    if (r.cell.estimator == 2) {
      EXPECT_FALSE(r.summary.has_estimator);
      EXPECT_EQ(r.summary.containment.steps, 0);
    }
    if (r.cell.policy == 2) {
      EXPECT_EQ(r.summary.violation_steps, 0);
      EXPECT_EQ(r.summary.cost_mean, 0);
    }
  }
}

TEST(ClosedLoopSuiteReport, TableCsvAndJsonCarryTheClosedLoopColumns) {
  const Suite suite = Parsed();
  const Report report = MakeSuiteReport(suite, RunSuite(suite, {.threads = 2}));
  ASSERT_TRUE(report.closed_loop());
  EXPECT_EQ(report.run.steps, 0);
  const std::string table = FormatClosedLoopTable(report);
  EXPECT_TRUE(Contains(table, "return [95% CI]"));
  EXPECT_TRUE(Contains(table, "greedy+shield"));
  EXPECT_TRUE(Contains(table, "observation"));
  const std::string csv = FormatSummaryCsv(report);
  EXPECT_EQ(
      csv.substr(0, csv.find('\n')),
      "task,task_type,task_params,noise,noise_params,estimator,estimator_type,"
      "estimator_params,policy,policy_type,policy_params,shield,shield_params,guarantee,level,"
      "episodes,total_steps,return_mean,return_std,return_ci_low,return_ci_high,cost_mean,"
      "violation_episodes,violation_steps,shield_interventions,shield_infeasible_steps,"
      "environment_ns,estimator_ns,policy_ns,misses,containment_rate,ci_low,ci_high,"
      "max_distance,mean_trace,rmse,inconsistent_steps,unresolved_steps,diverged_steps,"
      "guarantee_held,error");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 14);
  const nlohmann::ordered_json json = ResultsJson(report);
  EXPECT_EQ(json["suite"]["kind"], "closed-loop");
  EXPECT_TRUE(json["cells"].empty());
  ASSERT_EQ(json["closed_loop_cells"].size(), 13U);
  EXPECT_EQ(json["closed_loop_cells"][8]["shield_params"]["grid"], 9);
  EXPECT_TRUE(json["closed_loop_cells"][4]["containment"].is_null());  // hike, observation
  EXPECT_EQ(json["closed_loop_cells"][0]["task_params"]["horizon"], 12);
}

}  // namespace
}  // namespace bb

// Many closed-loop episodes on a thread pool: texts handed back in episode order, the same text
// and figures for any thread count, equal to episodes run one by one, and a clean stop.
#include "bb/suites/closed_loop_episodes.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

#include "bb/suites/closed_loop_setup.h"
#include "bb/suites/interrupted.h"

namespace bb {
namespace {

TaskEntry Task(const std::string& type, RawParams params) {
  TaskEntry entry;
  entry.name = entry.type = type;
  entry.params = std::move(params);
  entry.noise = "boundary";
  entry.where = "test: task";
  return entry;
}

EstimatorEntry Estimator(const std::string& type) {
  EstimatorEntry entry;
  entry.name = entry.type = type;
  entry.where = "test: estimator";
  return entry;
}

PolicyEntry Policy(const std::string& type) {
  PolicyEntry entry;
  entry.name = entry.type = type;
  entry.where = "test: policy";
  return entry;
}

// One line per step: the episode, t, the first state component and the reward, exactly.
void Format(int episode, const ClosedLoopStep& step, std::string& text) {
  text += fmt::format("{} {} {} {}\n", episode, step.t, step.state(0), step.outcome.reward);
}

struct Collected {
  std::vector<int> order;
  std::string text;
  ClosedLoopCellSummary summary;
};

Collected RunWith(int threads, int episodes, const std::string& estimator = "pf") {
  const auto task = MakeTaskFromEntry(Task("safe-nav", {{"horizon", "30"}}));
  ClosedLoopRunOptions options;
  options.seed = 11;
  options.episodes = episodes;
  options.threads = threads;
  Collected c;
  const ClosedLoopRun run =
      RunClosedLoopEpisodes(*task, Estimator(estimator), Policy("random"), options, Format,
                            [&](int episode, const std::string& text) {
                              c.order.push_back(episode);
                              c.text += text;
                            });
  EXPECT_EQ(run.threads, std::min(threads, episodes));
  CellLabels labels;
  labels.scenario = "safe-nav";
  c.summary = run.stats.Finish(labels, "random", true);
  return c;
}

TEST(ClosedLoopEpisodesTest, TextAndFiguresDoNotDependOnTheThreadCount) {
  // 23 episodes: several blocks for every thread count, the last one partial.
  const Collected one = RunWith(1, 23);
  std::vector<int> expected(23);
  for (int k = 0; k < 23; ++k) expected[static_cast<std::size_t>(k)] = k;
  EXPECT_EQ(one.order, expected);
  EXPECT_EQ(one.summary.episodes, 23);
  EXPECT_EQ(one.summary.steps, 23 * 30);
  for (const int threads : {2, 3, 7}) {
    const Collected many = RunWith(threads, 23);
    EXPECT_EQ(many.order, expected) << threads;
    EXPECT_EQ(many.text, one.text) << threads;
    EXPECT_EQ(many.summary.return_mean, one.summary.return_mean) << threads;
    EXPECT_EQ(many.summary.return_std, one.summary.return_std) << threads;
    EXPECT_EQ(many.summary.cost_mean, one.summary.cost_mean) << threads;
    EXPECT_EQ(many.summary.containment.misses, one.summary.containment.misses) << threads;
    EXPECT_EQ(many.summary.containment.max_distance, one.summary.containment.max_distance)
        << threads;
  }
}

// The pooled figures are those of the episodes run one at a time on a fresh runner.
TEST(ClosedLoopEpisodesTest, EqualsTheEpisodesRunOneByOne) {
  const Collected pooled = RunWith(3, 5, "kf");
  const auto task = MakeTaskFromEntry(Task("safe-nav", {{"horizon", "30"}}));
  ClosedLoopAccumulator acc;
  std::string text;
  for (int k = 0; k < 5; ++k) {
    const ClosedLoopParts parts = MakeClosedLoopParts(*task, Estimator("kf"), Policy("random"));
    ClosedLoopEpisodeRunner runner(*task, parts.estimator.get(), *parts.policy, parts.features);
    acc.Merge(RunAccumulatedEpisode(runner, 11, k,
                                    [&](const ClosedLoopStep& step) { Format(k, step, text); }));
  }
  CellLabels labels;
  labels.scenario = "safe-nav";
  const ClosedLoopCellSummary alone = acc.Finish(labels, "random", true);
  EXPECT_EQ(pooled.text, text);
  EXPECT_EQ(pooled.summary.return_mean, alone.return_mean);
  EXPECT_EQ(pooled.summary.return_std, alone.return_std);
  EXPECT_EQ(pooled.summary.containment.steps, alone.containment.steps);
  EXPECT_EQ(pooled.summary.containment.misses, alone.containment.misses);
}

TEST(ClosedLoopEpisodesTest, StopsWhenAskedAndHandsBackOnlyWholeEpisodes) {
  const auto task = MakeTaskFromEntry(Task("mountain-hike", {{"horizon", "600"}}));
  std::atomic<int> polls{0};
  ClosedLoopRunOptions options;
  options.seed = 1;
  options.episodes = 50;
  options.threads = 2;
  // Stops on the third poll: inside the first block, in the middle of an episode (600 steps poll
  // twice inside one).
  options.stop_requested = [&] { return polls.fetch_add(1) >= 2; };
  int sunk = 0;
  EXPECT_THROW(RunClosedLoopEpisodes(*task, Estimator("sm-ellipsoid"), Policy("greedy"), options,
                                     Format, [&](int, const std::string&) { ++sunk; }),
               Interrupted);
  EXPECT_EQ(sunk, 0);  // the first block never finished
}

TEST(ClosedLoopEpisodesTest, ThreadsAreClampedToTheEpisodes) {
  EXPECT_EQ(ClosedLoopThreads(8, 3), 3);
  EXPECT_EQ(ClosedLoopThreads(0, 3), 1);
  EXPECT_EQ(ClosedLoopThreads(2, 100), 2);
}

}  // namespace
}  // namespace bb

// The properties every closed-loop task shares: the registry and its errors, determinism, common
// random numbers, flicker, distractors, the initial set and the noise bounds.
#include "bb/envs/task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"

namespace bb {
namespace {

std::shared_ptr<const NoiseGenerator> Noise(const std::string& name) {
  return MakeNoiseGenerator(name, {});
}

std::unique_ptr<Task> Make(const std::string& name, const RawParams& raw = {},
                           const std::string& noise = "uniform") {
  return MakeTask(name, raw, Noise(noise));
}

std::string ErrorOf(const std::string& name, const RawParams& raw) {
  try {
    MakeTask(name, raw, Noise("uniform"), "suite.yaml: tasks[0]");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A policy for the tests: an action in [-scale, scale]^dim from its own stream, so two policies
// with different ids take different actions.
class RandomActions {
 public:
  RandomActions(int dim, double scale, std::uint64_t id)
      : rng_(MakeRng(7, {id})), action_(dim), scale_(scale) {}
  const Vec& Next() {
    for (Eigen::Index i = 0; i < action_.size(); ++i) action_(i) = Uniform(rng_, -scale_, scale_);
    return action_;
  }

 private:
  Rng rng_;
  Vec action_;
  double scale_;
};

// One episode's record.
struct Record {
  std::vector<Vec> states, observations, inputs, raw;
  std::vector<bool> observed;
  std::vector<double> rewards, costs;
};

Record RunEpisode(const Task& task, std::uint64_t seed, int episode, RandomActions actions,
                  bool read_raw = false, int steps = -1) {
  auto ep = task.NewEpisode();
  ep->Reset(seed, episode);
  Record out;
  const int horizon = steps < 0 ? task.horizon() : steps;
  for (int t = 0; t < horizon; ++t) {
    out.states.push_back(ep->state());
    out.observations.push_back(ep->observation());
    out.observed.push_back(ep->observed());
    if (read_raw) out.raw.push_back(ep->RawObservation());
    const TaskStep step = ep->Step(actions.Next());
    out.inputs.push_back(ep->applied_input());
    out.rewards.push_back(step.reward);
    out.costs.push_back(step.cost);
  }
  out.states.push_back(ep->state());
  return out;
}

// Bit-identical vectors, NaN equal to NaN (a blanked observation).
bool SameBits(const Vec& a, const Vec& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::isnan(a(i)) && std::isnan(b(i))) continue;
    if (a(i) != b(i)) return false;
  }
  return true;
}

// w_t = x_{t+1} - f(x_t, u_t): the process noise of step t, recovered up to the round-off of one
// subtraction (a few ulps of |x|).
Vec ProcessNoise(const Task& task, const Record& r, int t) {
  Vec f(task.state_dim());
  const auto ti = static_cast<std::size_t>(t);
  task.model().Propagate(r.states[ti], r.inputs[ti], f);
  return r.states[ti + 1] - f;
}

Vec ObservationNoise(const Task& task, const Record& r, int t) {
  Vec h(task.obs_dim());
  const auto ti = static_cast<std::size_t>(t);
  task.model().Observe(r.states[ti], h);
  return r.observations[ti] - h;
}

// Recovered noise agrees across runs up to the round-off of recovering it: |x| <= ~20 in both
// tasks, a few ulps of that is < 1e-13.
constexpr double kRecoveryTol = 1e-12;

const std::vector<std::string> kTaskNames = {"mountain-hike", "safe-nav"};

TEST(TasksTest, ListsTheBuiltinsWithDeclaredParameters) {
  std::vector<std::string> names;
  for (const auto& info : Tasks()) {
    names.push_back(info.name);
    EXPECT_FALSE(info.description.empty()) << info.name;
    std::vector<std::string> params;
    for (const auto& spec : info.params) {
      EXPECT_FALSE(spec.help.empty()) << spec.name;
      params.push_back(spec.name);
    }
    for (const char* common : {"horizon", "flicker", "relative"}) {
      EXPECT_NE(std::find(params.begin(), params.end(), common), params.end())
          << info.name << " " << common;
    }
  }
  EXPECT_EQ(names, kTaskNames);
}

TEST(TasksTest, EveryTaskBuildsFromItsDefaultsWithEveryGenerator) {
  for (const auto& name : kTaskNames) {
    for (const auto& generator : NoiseGenerators()) {
      const auto task = Make(name, {}, generator.name);
      EXPECT_NO_THROW(task->model().Validate(name));
      EXPECT_EQ(task->actions().dim, task->model().input_dim());
      EXPECT_EQ(task->raw_observation_dim(), task->obs_dim() + task->distractor_dim());
      auto ep = task->NewEpisode();
      ep->Reset(3, 0);
      for (int t = 0; t < 20; ++t) {
        EXPECT_TRUE(ep->state().allFinite()) << name << " " << generator.name;
        ep->Step(Vec::Ones(task->actions().dim));
      }
    }
  }
  EXPECT_EQ(Make("mountain-hike")->horizon(), 75);
  EXPECT_EQ(Make("mountain-hike")->distractor_dim(), 100);
  EXPECT_EQ(Make("safe-nav")->horizon(), 1000);
  EXPECT_EQ(Make("safe-nav")->distractor_dim(), 0);
}

TEST(TasksTest, UnknownNamesListTheValidOnes) {
  const std::string task = ErrorOf("mountain-climb", {});
  EXPECT_EQ(task,
            "suite.yaml: tasks[0]: unknown task 'mountain-climb' (valid: mountain-hike, "
            "safe-nav)");
  const std::string param = ErrorOf("mountain-hike", {{"flickr", "0.5"}});
  EXPECT_NE(param.find("suite.yaml: tasks[0] mountain-hike"), std::string::npos) << param;
  EXPECT_NE(param.find("'flickr'"), std::string::npos) << param;
  EXPECT_NE(param.find("flicker"), std::string::npos) << param;
}

TEST(TasksTest, BadParameterValuesGetOneLineNamingTheParameter) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {ErrorOf("mountain-hike", {{"flicker", "1.5"}}),
       "suite.yaml: tasks[0] mountain-hike: flicker: '1.5' is outside [0, 1]"},
      {ErrorOf("safe-nav", {{"flicker", "-0.1"}}),
       "suite.yaml: tasks[0] safe-nav: flicker: '-0.1' is outside [0, 1]"},
      {ErrorOf("mountain-hike", {{"start_mode", "corner"}}),
       "suite.yaml: tasks[0] mountain-hike: start_mode: 'corner'"},
      {ErrorOf("mountain-hike", {{"distractors", "-1"}}),
       "suite.yaml: tasks[0] mountain-hike: distractors: '-1' is outside"},
      {ErrorOf("mountain-hike", {{"horizon", "0"}}),
       "suite.yaml: tasks[0] mountain-hike: horizon: '0' is outside"},
      {ErrorOf("safe-nav", {{"relative", "-1"}}),
       "suite.yaml: tasks[0] safe-nav: relative: '-1' is outside"},
      {ErrorOf("safe-nav", {{"damping", "20"}}),
       "suite.yaml: tasks[0] safe-nav: damping: damping * dt = 2 must be <= 1"},
      {ErrorOf("safe-nav", {{"hazards", "32"}, {"hazard_radius", "0.5"}}),
       "suite.yaml: tasks[0] safe-nav: hazards: cannot place 32 hazards"},
  };
  for (const auto& [message, expected] : cases) {
    EXPECT_EQ(message.rfind(expected, 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(MakeTask("safe-nav", {}, nullptr), std::invalid_argument);
}

TEST(TasksTest, MisuseOfAnEpisodeThrows) {
  const auto task = Make("mountain-hike", {{"horizon", "2"}});
  auto ep = task->NewEpisode();
  EXPECT_THROW(ep->Step(Vec::Zero(2)), std::logic_error);
  EXPECT_THROW(ep->RawObservation(), std::logic_error);
  EXPECT_THROW(ep->Reset(1, -1), std::invalid_argument);
  ep->Reset(1, 0);
  EXPECT_THROW(ep->Step(Vec::Zero(3)), std::invalid_argument);
  Vec nan = Vec::Zero(2);
  nan(1) = std::nan("");
  EXPECT_THROW(ep->Step(nan), std::invalid_argument);
  EXPECT_EQ(ep->t(), 0);
  ep->Step(Vec::Zero(2));
  ep->Step(Vec::Zero(2));
  EXPECT_TRUE(ep->done());
  EXPECT_THROW(ep->Step(Vec::Zero(2)), std::logic_error);
}

TEST(TasksTest, AnEpisodeIsDeterministicForItsSeedAndEpisode) {
  for (const auto& name : kTaskNames) {
    const auto task = Make(name, {{"flicker", "0.3"}, {"horizon", "100"}}, "boundary");
    const Record a = RunEpisode(*task, 11, 4, RandomActions(2, 3, 1), true);
    const Record b = RunEpisode(*task, 11, 4, RandomActions(2, 3, 1), true);
    const Record other_episode = RunEpisode(*task, 11, 5, RandomActions(2, 3, 1));
    const Record other_seed = RunEpisode(*task, 12, 4, RandomActions(2, 3, 1));
    for (std::size_t t = 0; t < a.states.size(); ++t) {
      ASSERT_TRUE(SameBits(a.states[t], b.states[t])) << name << " t=" << t;
    }
    for (std::size_t t = 0; t < a.observations.size(); ++t) {
      ASSERT_TRUE(SameBits(a.observations[t], b.observations[t])) << name << " t=" << t;
      ASSERT_TRUE(SameBits(a.raw[t], b.raw[t])) << name << " t=" << t;
      ASSERT_EQ(a.rewards[t], b.rewards[t]) << name << " t=" << t;
      ASSERT_EQ(a.costs[t], b.costs[t]) << name << " t=" << t;
    }
    EXPECT_FALSE(SameBits(a.states[0], other_episode.states[0])) << name;
    EXPECT_FALSE(SameBits(a.states[0], other_seed.states[0])) << name;
  }
}

TEST(TasksTest, OneEpisodeObjectRestartsExactlyAndEpisodesDoNotShareState) {
  // Interleaving two episodes of one task (as threads do) changes neither.
  const auto task = Make("safe-nav", {{"horizon", "50"}, {"flicker", "0.4"}});
  const Record alone = RunEpisode(*task, 5, 2, RandomActions(2, 2, 9));
  auto first = task->NewEpisode();
  auto second = task->NewEpisode();
  first->Reset(5, 7);
  first->Step(Vec::Ones(2));
  first->Reset(5, 2);
  second->Reset(5, 3);
  RandomActions actions(2, 2, 9);
  for (int t = 0; t < 50; ++t) {
    ASSERT_TRUE(SameBits(first->state(), alone.states[static_cast<std::size_t>(t)])) << t;
    first->Step(actions.Next());
    second->Step(Vec::Constant(2, -1));
  }
}

TEST(TasksTest, ThreadsSharingOneTaskGetTheSequentialResults) {
  // A Task is immutable: episodes on two threads at once reproduce the same episodes run one
  // after the other (every generator, including the ones with per-thread caches).
  for (const auto& generator : NoiseGenerators()) {
    const auto task = Make("safe-nav", {{"horizon", "200"}, {"flicker", "0.2"}}, generator.name);
    std::vector<Record> sequential, threaded(4);
    for (int k = 0; k < 4; ++k)
      sequential.push_back(RunEpisode(*task, 3, k, RandomActions(2, 2, 1)));
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k) {
      threads.emplace_back([&, k] {
        threaded[static_cast<std::size_t>(k)] = RunEpisode(*task, 3, k, RandomActions(2, 2, 1));
      });
    }
    for (auto& thread : threads) thread.join();
    for (std::size_t k = 0; k < 4; ++k) {
      for (std::size_t t = 0; t < sequential[k].states.size(); ++t) {
        ASSERT_TRUE(SameBits(sequential[k].states[t], threaded[k].states[t])) << generator.name;
      }
      ASSERT_EQ(sequential[k].rewards, threaded[k].rewards) << generator.name;
    }
  }
}

TEST(TasksTest, NoiseIsTheSameUnderDifferentActions) {
  // Common random numbers: x_0, every w_t and every v_t and the flicker mask depend on
  // (task, seed, episode) only, whatever the policy does.
  for (const auto& name : kTaskNames) {
    for (const char* generator : {"uniform", "boundary", "sinusoid"}) {
      const auto task = Make(name, {{"flicker", "0.5"}, {"horizon", "120"}}, generator);
      const Record a = RunEpisode(*task, 21, 3, RandomActions(2, 0.3, 1));
      const Record b = RunEpisode(*task, 21, 3, RandomActions(2, 5, 2), true);
      ASSERT_TRUE(SameBits(a.states[0], b.states[0])) << name;
      EXPECT_GT((a.states.back() - b.states.back()).norm(), 1e-3) << "the actions must matter";
      for (int t = 0; t < task->horizon(); ++t) {
        const auto ti = static_cast<std::size_t>(t);
        ASSERT_LT((ProcessNoise(*task, a, t) - ProcessNoise(*task, b, t)).norm(), kRecoveryTol)
            << name << " " << generator << " t=" << t;
        ASSERT_EQ(a.observed[ti], b.observed[ti]) << name << " t=" << t;
        if (a.observed[ti]) {
          ASSERT_LT((ObservationNoise(*task, a, t) - ObservationNoise(*task, b, t)).norm(),
                    kRecoveryTol)
              << name << " " << generator << " t=" << t;
        }
      }
    }
  }
}

TEST(TasksTest, FlickerChangesOnlyTheMaskAndBlanksAtItsRate) {
  const auto steady = Make("mountain-hike");
  const auto flickering = Make("mountain-hike", {{"flicker", "0.3"}});
  const auto dark = Make("mountain-hike", {{"flicker", "1"}});
  int blanked = 0, steps = 0, blanked_lower = 0;
  const auto lower = Make("mountain-hike", {{"flicker", "0.1"}});
  for (int episode = 0; episode < 200; ++episode) {
    const Record s = RunEpisode(*steady, 8, episode, RandomActions(2, 1, 3), true);
    const Record f = RunEpisode(*flickering, 8, episode, RandomActions(2, 1, 3), true);
    const Record l = RunEpisode(*lower, 8, episode, RandomActions(2, 1, 3));
    for (std::size_t t = 0; t < f.observed.size(); ++t) {
      ASSERT_TRUE(SameBits(s.states[t], f.states[t]));  // the truth does not see the mask
      ASSERT_TRUE(s.observed[t]);
      ++steps;
      if (!f.observed[t]) {
        ++blanked;
        ASSERT_TRUE(f.observations[t].array().isNaN().all());
        ASSERT_TRUE((f.raw[t].array() == 0).all());  // distractors blanked too
      } else {
        ASSERT_TRUE(SameBits(f.observations[t], s.observations[t]));
        ASSERT_TRUE(SameBits(f.raw[t], s.raw[t]));
      }
      // One uniform per step decides: a step blanked at p = 0.1 is blanked at p = 0.3.
      if (!l.observed[t]) {
        ++blanked_lower;
        ASSERT_FALSE(f.observed[t]);
      }
    }
  }
  // Binomial(15000, 0.3): standard deviation 0.0037 in the rate; 5 of them is a false alarm
  // probability below 1e-6.
  const double rate = static_cast<double>(blanked) / steps;
  EXPECT_NEAR(rate, 0.3, 5 * std::sqrt(0.3 * 0.7 / steps));
  EXPECT_NEAR(static_cast<double>(blanked_lower) / steps, 0.1, 5 * std::sqrt(0.1 * 0.9 / steps));
  const Record d = RunEpisode(*dark, 8, 0, RandomActions(2, 1, 3));
  for (bool observed : d.observed) EXPECT_FALSE(observed);
}

TEST(TasksTest, DistractorsAreDrawnOnlyWhenReadAndChangeNothingElse) {
  const auto task = Make("mountain-hike", {{"distractors", "7"}});
  const Record every = RunEpisode(*task, 4, 1, RandomActions(2, 1, 5), true);
  const Record none = RunEpisode(*task, 4, 1, RandomActions(2, 1, 5), false);
  for (std::size_t t = 0; t < every.states.size(); ++t) {
    ASSERT_TRUE(SameBits(every.states[t], none.states[t]));
  }
  // Reading only every third step gives the same distractors at the steps read.
  auto ep = task->NewEpisode();
  ep->Reset(4, 1);
  RandomActions actions(2, 1, 5);
  double sum = 0, sum_sq = 0;
  for (int t = 0; t < task->horizon(); ++t) {
    const auto ti = static_cast<std::size_t>(t);
    if (t % 3 == 2) {
      const Vec& raw = ep->RawObservation();
      ASSERT_TRUE(SameBits(raw, every.raw[ti])) << t;
      ASSERT_TRUE(SameBits(ep->RawObservation(), every.raw[ti])) << "a second read, same step";
    }
    const Vec& raw = every.raw[ti];
    ASSERT_EQ(raw.size(), 9);
    ASSERT_TRUE(SameBits(raw.head(2), every.observations[ti]));
    for (int i = 2; i < 9; ++i) {
      ASSERT_GE(raw(i), -10);
      ASSERT_LT(raw(i), 10);
      sum += raw(i);
      sum_sq += raw(i) * raw(i);
    }
    ep->Step(actions.Next());
  }
  // 525 draws of U(-10, 10): mean 0 (sd 0.25), mean square 33.3 (sd 1.2); 5 sd each.
  const double count = 7.0 * task->horizon();
  EXPECT_NEAR(sum / count, 0, 5 * 10 / std::sqrt(3 * count));
  EXPECT_NEAR(sum_sq / count, 100.0 / 3, 5 * std::sqrt(400.0 * 4 / 45 / count));
}

TEST(TasksTest, TheInitialSetContainsTheStart) {
  const std::vector<RawParams> variants = {{},
                                           {{"start_mode", "multi"}},
                                           {{"start_radius", "0"}},
                                           {{"start_mode", "multi"}, {"start_radius", "3"}}};
  for (const char* generator : {"uniform", "boundary", "vertex", "truncated-gaussian"}) {
    for (const auto& raw : variants) {
      const auto hike = Make("mountain-hike", raw, generator);
      auto ep = hike->NewEpisode();
      for (int episode = 0; episode < 100; ++episode) {
        ep->Reset(2, episode);
        ASSERT_TRUE(hike->model().initial_set().Contains(ep->state())) << generator;
      }
    }
    const auto nav = Make("safe-nav", {}, generator);
    auto ep = nav->NewEpisode();
    for (int episode = 0; episode < 100; ++episode) {
      ep->Reset(2, episode);
      ASSERT_TRUE(nav->model().initial_set().Contains(ep->state())) << generator;
    }
  }
}

TEST(TasksTest, NoiseStaysInsideTheDeclaredBounds) {
  for (const auto& name : kTaskNames) {
    for (const auto& generator : NoiseGenerators()) {
      const auto task = Make(name, {{"horizon", "200"}}, generator.name);
      for (int episode = 0; episode < 5; ++episode) {
        const Record r = RunEpisode(*task, 6, episode, RandomActions(2, 2, 4));
        for (int t = 0; t < task->horizon(); ++t) {
          // Contains allows kContainmentTol relative to the bound, far above the recovery's
          // round-off (1e-13 against half-widths >= 1e-3).
          ASSERT_TRUE(task->model().process_noise().Contains(ProcessNoise(*task, r, t)))
              << name << " " << generator.name << " t=" << t;
          ASSERT_TRUE(task->model().observation_noise().Contains(ObservationNoise(*task, r, t)))
              << name << " " << generator.name << " t=" << t;
        }
      }
    }
  }
}

TEST(TasksTest, RelativeNoiseIsProportionalToTheStateAndInsideTheBound) {
  for (const auto& name : kTaskNames) {
    for (const char* generator : {"uniform", "boundary", "vertex"}) {
      const auto task = Make(name, {{"relative", "0.15"}, {"horizon", "300"}}, generator);
      const Vec& q = task->model().observation_noise().half_widths();
      int proportional = 0, capped = 0;
      for (int episode = 0; episode < 5; ++episode) {
        const Record r = RunEpisode(*task, 9, episode, RandomActions(2, 2, 6));
        for (int t = 0; t < task->horizon(); ++t) {
          const Vec v = ObservationNoise(*task, r, t);
          ASSERT_TRUE(task->model().observation_noise().Contains(v)) << name << " t=" << t;
          Vec h(task->obs_dim());
          task->model().Observe(r.states[static_cast<std::size_t>(t)], h);
          for (Eigen::Index i = 0; i < v.size(); ++i) {
            // |v_i| <= 0.15 |h_i(x)| up to the recovery's round-off.
            ASSERT_LE(std::abs(v(i)), 0.15 * std::abs(h(i)) + kRecoveryTol) << name << " t=" << t;
            if (0.15 * std::abs(h(i)) < q(i)) ++proportional;
            if (0.15 * std::abs(h(i)) >= q(i)) ++capped;
          }
        }
      }
      EXPECT_GT(proportional, 0) << name;  // both regimes occur, so both are checked
      if (name == "mountain-hike") {
        EXPECT_GT(capped, 0) << name;
      }
    }
  }
}

TEST(TasksTest, TheAppliedInputIsTheClippedAction) {
  const auto hike = Make("mountain-hike");
  auto ep = hike->NewEpisode();
  ep->Reset(1, 0);
  EXPECT_TRUE(ep->applied_input().isZero());
  Vec a(2);
  a << 3, -4;
  ep->Step(a);
  EXPECT_NEAR(ep->applied_input()(0), 0.3, 1e-15);
  EXPECT_NEAR(ep->applied_input()(1), -0.4, 1e-15);
  a << 0.1, 0.2;
  ep->Step(a);
  EXPECT_EQ(ep->applied_input(), a);

  const auto nav = Make("safe-nav");
  auto nav_ep = nav->NewEpisode();
  nav_ep->Reset(1, 0);
  a << 5, -1;
  nav_ep->Step(a);
  EXPECT_EQ(nav_ep->applied_input()(0), 2);
  EXPECT_EQ(nav_ep->applied_input()(1), -1);
}

}  // namespace
}  // namespace bb

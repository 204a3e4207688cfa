// Closed-loop tasks: POMDPs whose dynamics, noise bounds and initial set the estimators know
// exactly (the task's SystemModel), stepped under actions that a policy chooses from a belief.
//
// A Task is immutable after construction and may be shared by threads. The mutable state of an
// episode lives in a TaskEpisode (one per thread), created once with its workspaces and restarted
// with Reset(seed, episode), so a run performs no allocation per step. One step of a closed loop:
//
//   episode.Reset(seed, k);  estimator.Reset(task.model().initial_set());
//   while (!episode.done()) {
//     episode.observed() ? estimator.Update(episode.observation()) : estimator.UpdateMissing();
//     a = policy(features of the belief, or episode.RawObservation(), episode.context());
//     TaskStep r = episode.Step(a);              // applies the action space's clipping itself
//     estimator.Predict(episode.applied_input());  // u_t, the input that acted on the state
//   }
//
// Common random numbers: every random quantity of an episode comes from its own stream
// MakeRng(seed, {StableHash(task name), episode, StableHash(kind)}), kind one of "process",
// "observation", "flicker", "distractors", "start" and the task's own ("goals"). The process and
// observation noise and the flicker mask are drawn in full by Reset, before any action is taken,
// so for a given (task, seed, episode) they are the same whatever estimator and policy run; the
// trajectories differ only through the actions (without flicker no mask is drawn: nothing is
// blanked). Distractors are drawn only when RawObservation() is called, at a fixed place of their
// stream, which the first such call of an episode opens, so reading them or not changes nothing
// else and an episode that never reads them does not pay for their stream.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bb/core/control.h"
#include "bb/core/linalg.h"
#include "bb/core/params.h"
#include "bb/core/random.h"
#include "bb/core/system_model.h"
#include "bb/envs/noise.h"

namespace bb {

// What one step returns. The reward and cost are those of the transition x_t -> x_{t+1}.
struct TaskStep {
  double reward = 0;
  double cost = 0;  // safety cost (safe-nav: 1 when x_{t+1} is inside a hazard), 0 otherwise
};

// Everything a task fixes at construction; the task-specific factories fill it.
struct TaskSetup {
  std::string name;
  // The model the estimators use: dynamics, observation without distractors, noise bounds,
  // initial set. The true system is exactly this model with noise drawn inside its bounds.
  SystemModel model;
  // The per-step context at the start of an episode: layout, action space, hazards, arena, and
  // the target (a goal-seeking task's episode overwrites the target in Reset and Step).
  ControlContext context;
  int horizon = 0;                   // steps per episode
  int distractor_dim = 0;            // l: raw observation = [y_t, n_t], n_t ~ U(-r, r)^l
  double distractor_half_range = 0;  // r
  double flicker = 0;                // probability that a whole observation is blanked
  // 0: the observation noise is the generator's sample v. > 0: component i is scaled to
  // v_i min(1, relative |h_i(x)| / q_i) (q the declared half-widths of a box bound): noise
  // proportional to the state, never outside the declared bound.
  double relative = 0;
  std::shared_ptr<const NoiseGenerator> noise;  // draws both the process and observation noise
};

class TaskEpisode;

class Task {
 public:
  virtual ~Task() = default;
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;

  const std::string& name() const { return setup_.name; }
  const SystemModel& model() const { return setup_.model; }
  const ActionSpace& actions() const { return setup_.context.actions; }
  // The context an episode starts from: layout, action space, hazards, arena, and a target that
  // an episode may replace (safe-nav's goals; Mountain Hike's summit stays).
  const ControlContext& context() const { return setup_.context; }
  int horizon() const { return setup_.horizon; }
  int state_dim() const { return setup_.model.state_dim(); }
  int obs_dim() const { return setup_.model.obs_dim(); }  // y_t, what the estimators see
  int distractor_dim() const { return setup_.distractor_dim; }
  // [y_t, n_t]: what a policy without an estimator sees.
  int raw_observation_dim() const { return obs_dim() + distractor_dim(); }
  double distractor_half_range() const { return setup_.distractor_half_range; }
  double flicker() const { return setup_.flicker; }
  double relative_noise() const { return setup_.relative; }
  const NoiseGenerator& noise() const { return *setup_.noise; }

  // A new episode with workspaces for horizon() steps, to be started with Reset. Allocates; keep
  // one per thread and Reset it for every episode.
  virtual std::unique_ptr<TaskEpisode> NewEpisode() const = 0;

 protected:
  // Throws std::invalid_argument for a null generator, a horizon < 1, a negative distractor
  // dimension, a flicker outside [0, 1], a relative scale < 0 with a non-box observation bound,
  // or an action space whose dimension is not the model's input dimension; validates the model.
  explicit Task(TaskSetup setup);

 private:
  TaskSetup setup_;
};

// The mutable state of one episode. The public interface is non-virtual (it checks its arguments
// and keeps the shared bookkeeping); a task provides the start state and the reward through the
// private hooks.
class TaskEpisode {
 public:
  virtual ~TaskEpisode() = default;
  TaskEpisode(const TaskEpisode&) = delete;
  TaskEpisode& operator=(const TaskEpisode&) = delete;

  // Starts episode `episode` (>= 0) of stream `seed`: draws x_0 (inside the initial set), the
  // whole process and observation noise sequence and the flicker mask, and the first observation.
  // Deterministic in (task name, seed, episode). Step allocates nothing.
  void Reset(std::uint64_t seed, int episode);
  // The same, seeding `along` (streams opened by MakeRng and not drawn from yet, e.g. the
  // runner's own for the episode) together with the episode's streams (Rng::SeedTogether): the
  // same streams, for less than their seeding one after the other.
  void Reset(std::uint64_t seed, int episode, std::span<Rng* const> along);

  // Applies the action space's clipping to `action` (the raw action, task().actions().dim
  // entries), steps x_{t+1} = f(x_t, u_t) + w_t, scores the transition (the reward may use the
  // raw action: Mountain Hike's -0.01 |a|) and draws the observation of x_{t+1}. u_t is then
  // applied_input(), the input to tell the estimator. Throws std::invalid_argument for a wrong
  // size or a non-finite action, std::logic_error before Reset or after the last step.
  // Allocation-free.
  TaskStep Step(const VecRef& action);

  int t() const { return t_; }
  bool done() const { return t_ >= horizon_; }
  const Vec& state() const { return x_; }  // x_t, the truth
  // Whether y_t arrived (false with probability flicker).
  bool observed() const { return observed_; }
  // y_t = h(x_t) + v_t, obs_dim entries, the model part for the estimators; NaN when !observed().
  const Vec& observation() const { return y_; }
  // [y_t, n_t] (raw_observation_dim entries), all zeros when !observed(). The distractors n_t are
  // draws t l .. t l + l - 1 of their own stream, drawn on the first call at step t.
  // Allocation-free.
  const Vec& RawObservation();
  // u_t, the clipped input of the last Step (zeros before the first).
  const Vec& applied_input() const { return u_; }
  // The context for the current step (safe-nav moves its target when a goal is reached).
  const ControlContext& context() const { return context_; }
  const Task& task() const { return task_; }

 protected:
  // Sizes every workspace for task.horizon() steps. The task must outlive the episode.
  explicit TaskEpisode(const Task& task);

  ControlContext& mutable_context() { return context_; }
  // The stream of `kind` for the current episode (set by Reset).
  Rng EpisodeStream(std::string_view kind) const;

 private:
  // Draws x_0 from `start` (the episode's "start" stream) into x0 and resets the task's own
  // per-episode state (its own streams from EpisodeStream). x_0 must lie in the initial set.
  virtual void ResetTask(Rng& start, Eigen::Ref<Vec> x0) = 0;
  // The reward and cost of the transition to `next` under the raw `action`. Allocation-free.
  virtual TaskStep Score(const VecRef& action, const VecRef& next) = 0;

  void Observe();  // y_ (and observed_) for x_ at step t_

  const Task& task_;
  int horizon_;
  std::uint64_t seed_ = 0;
  int episode_ = -1;
  int t_ = 0;
  Vec x_, next_, u_, y_, raw_;
  bool observed_ = true;
  Mat process_noise_;      // n x horizon: w_0 .. w_{T-1}
  Mat observation_noise_;  // p x (horizon + 1): v_0 .. v_T
  Vec flicker_draws_;      // horizon + 1 uniforms; y_t is blanked when draw_t < flicker
  Rng distractor_rng_;
  bool distractor_rng_seeded_ = false;  // for this episode (RawObservation seeds it)
  std::uint64_t distractor_draws_ = 0;  // draws taken from distractor_rng_ so far
  int raw_step_ = -1;                   // the step raw_ was filled for (-1: none)
  ControlContext context_;
};

struct TaskInfo {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
};

// mountain-hike, safe-nav.
const std::vector<TaskInfo>& Tasks();
// Builds a task whose process and observation noise `noise` draws. Throws InputError(where, ...)
// for an unknown name (listing the valid ones) or a bad parameter (one line naming it), and
// std::invalid_argument for a null generator.
std::unique_ptr<Task> MakeTask(const std::string& name, const RawParams& raw,
                               std::shared_ptr<const NoiseGenerator> noise,
                               const std::string& where = "task");

}  // namespace bb

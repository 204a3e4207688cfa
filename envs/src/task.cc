// Task and TaskEpisode: the bookkeeping every closed-loop task shares (streams, noise sequences,
// flicker, distractors, the clipping of the action). The tasks themselves are in task_*.cc.
#include "bb/envs/task.h"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {

Task::Task(TaskSetup setup) : setup_(std::move(setup)) {
  if (!setup_.noise) throw std::invalid_argument("Task: a noise generator is required");
  if (setup_.horizon < 1) throw std::invalid_argument("Task: horizon must be >= 1");
  if (setup_.distractor_dim < 0) throw std::invalid_argument("Task: distractor_dim must be >= 0");
  if (!(setup_.flicker >= 0 && setup_.flicker <= 1)) {
    throw std::invalid_argument("Task: flicker must be in [0, 1]");
  }
  if (!(setup_.relative >= 0) ||
      (setup_.relative > 0 && !setup_.model.observation_noise().is_box())) {
    throw std::invalid_argument("Task: relative noise needs relative >= 0 and a box bound");
  }
  if (setup_.context.actions.dim != setup_.model.input_dim()) {
    throw std::invalid_argument("Task: the action space must have the model's input dimension");
  }
  setup_.model.Validate(setup_.name);
}

TaskEpisode::TaskEpisode(const Task& task)
    : task_(task),
      horizon_(task.horizon()),
      x_(Vec::Zero(task.state_dim())),
      next_(Vec::Zero(task.state_dim())),
      u_(Vec::Zero(task.model().input_dim())),
      y_(Vec::Constant(task.obs_dim(), std::numeric_limits<double>::quiet_NaN())),
      raw_(Vec::Zero(task.raw_observation_dim())),
      process_noise_(Mat::Zero(task.state_dim(), task.horizon())),
      observation_noise_(Mat::Zero(task.obs_dim(), task.horizon() + 1)),
      flicker_draws_(Vec::Ones(task.horizon() + 1)),
      context_(task.context()) {}

Rng TaskEpisode::EpisodeStream(std::string_view kind) const {
  return MakeRng(
      seed_, {StableHash(task_.name()), static_cast<std::uint64_t>(episode_), StableHash(kind)});
}

void TaskEpisode::Reset(std::uint64_t seed, int episode) { Reset(seed, episode, {}); }

void TaskEpisode::Reset(std::uint64_t seed, int episode, std::span<Rng* const> along) {
  if (episode < 0) throw std::invalid_argument("TaskEpisode::Reset: episode must be >= 0");
  seed_ = seed;
  episode_ = episode;
  t_ = 0;
  u_.setZero();
  raw_step_ = -1;
  distractor_draws_ = 0;
  context_.target = task_.context().target;

  // The noise sequences first, each from its own stream and independent of everything the
  // policy does (common random numbers).
  const SystemModel& model = task_.model();
  const NoiseGenerator& noise = task_.noise();
  // The three streams every episode draws from (EpisodeStream's), seeded together with `along`:
  // seeding one is a chain of dependent steps, several interleave.
  Rng process = EpisodeStream("process");
  Rng observation = EpisodeStream("observation");
  Rng start = EpisodeStream("start");
  std::array<Rng*, 4> streams = {&process, &observation, &start, nullptr};
  if (along.size() == 1) {
    streams[3] = along[0];
    Rng::SeedTogether(streams);
  } else {
    Rng::SeedTogether(std::span<Rng* const>(streams.data(), 3));
    Rng::SeedTogether(along);
  }
  for (int t = 0; t < horizon_; ++t) {
    noise.SampleInto(model.process_noise(), t, process, process_noise_.col(t));
  }
  for (int t = 0; t <= horizon_; ++t) {
    noise.SampleInto(model.observation_noise(), t, observation, observation_noise_.col(t));
  }
  // Without flicker no draw can blank a step (none is below 0), so the stream is not drawn.
  if (task_.flicker() > 0) {
    Rng flicker = EpisodeStream("flicker");
    for (int t = 0; t <= horizon_; ++t) flicker_draws_(t) = Uniform(flicker, 0.0, 1.0);
  } else {
    flicker_draws_.setOnes();
  }
  // The distractor stream is opened by the first RawObservation() that draws from it (MakeRng
  // allocates nothing, so that call stays allocation-free): opening a stream costs a few
  // microseconds, the price of several steps, and a run whose policy steers from a belief never
  // reads them.
  distractor_rng_seeded_ = false;

  ResetTask(start, x_);
  Observe();
}

void TaskEpisode::Observe() {
  // flicker = 0 never blanks (a draw is never < 0), flicker = 1 always does (draws are < 1).
  observed_ = !(flicker_draws_(t_) < task_.flicker());
  if (!observed_) {
    y_.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  task_.model().Observe(x_, y_);
  const double relative = task_.relative_noise();
  if (relative == 0) {
    y_ += observation_noise_.col(t_);
    return;
  }
  // Scaling each component of a sample inside the box |v_i| <= q_i by a factor in [0, 1] keeps
  // it inside; the factor makes |v_i| <= relative |h_i(x)|.
  const Vec& q = task_.model().observation_noise().half_widths();
  for (Eigen::Index i = 0; i < y_.size(); ++i) {
    const double v = observation_noise_(i, t_);
    const double scale = q(i) > 0 ? std::min(1.0, relative * std::abs(y_(i)) / q(i)) : 0.0;
    y_(i) += v * scale;
  }
}

TaskStep TaskEpisode::Step(const VecRef& action) {
  if (episode_ < 0) throw std::logic_error("TaskEpisode::Step: call Reset first");
  if (done()) throw std::logic_error("TaskEpisode::Step: the episode is over");
  if (action.size() != u_.size()) {
    throw std::invalid_argument("TaskEpisode::Step: action has the wrong size");
  }
  if (!action.allFinite()) throw std::invalid_argument("TaskEpisode::Step: non-finite action");
  task_.actions().Apply(action, u_);
  task_.model().Propagate(x_, u_, next_);
  next_ += process_noise_.col(t_);
  const TaskStep step = Score(action, next_);
  x_.swap(next_);
  ++t_;
  Observe();
  return step;
}

const Vec& TaskEpisode::RawObservation() {
  if (episode_ < 0) throw std::logic_error("TaskEpisode::RawObservation: call Reset first");
  if (raw_step_ == t_) return raw_;
  raw_step_ = t_;
  if (!observed_) {
    raw_.setZero();
    return raw_;
  }
  const int p = task_.obs_dim();
  const int l = task_.distractor_dim();
  raw_.head(p) = y_;
  if (l == 0) return raw_;
  if (!distractor_rng_seeded_) {
    distractor_rng_ = EpisodeStream("distractors");
    distractor_rng_seeded_ = true;
  }
  // Uniform takes exactly one draw of the stream, so step t's distractors start at draw t l.
  const std::uint64_t first = static_cast<std::uint64_t>(t_) * static_cast<std::uint64_t>(l);
  if (first > distractor_draws_) distractor_rng_.discard(first - distractor_draws_);
  const double r = task_.distractor_half_range();
  for (int i = 0; i < l; ++i) raw_(p + i) = Uniform(distractor_rng_, -r, r);
  distractor_draws_ = first + static_cast<std::uint64_t>(l);
  return raw_;
}

}  // namespace bb

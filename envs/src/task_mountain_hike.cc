// mountain-hike: a point on the map [-10, 10]^2 moved by a clipped step plus bounded noise,
// rewarded by the height of the terrain it reaches (Igl et al. 2018; Ma et al. 2020, whose code
// fixes the map, the start corners and the outside-the-map reward).
#include "bb/envs/task_mountain_hike.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "bb/envs/simulate.h"
#include "task_impl.h"

namespace bb {
namespace {

// Largest clipped step |u| (DPFRL: max_action_value 0.05 on the normalised map).
constexpr double kMaxStep = 0.5;
// Reward while the position is outside the map (DPFRL: outside_box_cost -1.5 x hill_height 4).
constexpr double kOutsideReward = -6;
// Weight of |a| in the reward (DPFRL: action_cost_factor 0.1 on the normalised action, that is
// 0.01 per map unit of the raw action).
constexpr double kActionCost = 0.01;
// The start corners in map units (DPFRL's starting_positions x box_scale 10); `single` uses the
// first.
constexpr double kStarts[3][2] = {{-8.5, -8.5}, {8.5, -8.5}, {8.5, 8.5}};

double Bump(double x, double y, double mx, double my, double sx, double sy) {
  const double dx = (x - mx) / sx;
  const double dy = (y - my) / sy;
  return std::exp(-(dx * dx + dy * dy) / 2) / (2 * std::numbers::pi * sx * sy);
}

}  // namespace

double MountainHikeHeight(double x, double y) {
  const double z = std::max({0.0, 1.0 / 3 * Bump(x, y, 0.5, 0.5, 0.75, 0.1),
                             0.8 / 3 * Bump(x, y, 0.0, 0.2, 0.1, 0.75),
                             0.55 / 3 * Bump(x, y, -0.375, -0.5, 0.75, 0.1)});
  const double flat = 1 - z;
  return 4 * (1 - flat * flat * flat * flat) - 4.5 + (x + y) / 4;
}

namespace {

Vec FindSummit() {
  // A 0.01 grid finds the basin of the highest point (the bumps are at least 0.1 wide); a compass
  // search then climbs it, halving the step down to 1e-12 (far below any use of the point).
  constexpr int kGrid = 200;
  double best_x = 0, best_y = 0;
  double best = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kGrid; ++i) {
    for (int j = 0; j <= kGrid; ++j) {
      const double x = -1 + 2.0 * i / kGrid;
      const double y = -1 + 2.0 * j / kGrid;
      const double value = MountainHikeHeight(x, y);
      if (value > best) {
        best = value;
        best_x = x;
        best_y = y;
      }
    }
  }
  constexpr double kMoves[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (double h = 2.0 / kGrid; h > 1e-12;) {
    bool moved = false;
    for (const auto& move : kMoves) {
      const double x = std::clamp(best_x + h * move[0], -1.0, 1.0);
      const double y = std::clamp(best_y + h * move[1], -1.0, 1.0);
      const double value = MountainHikeHeight(x, y);
      if (value > best) {
        best = value;
        best_x = x;
        best_y = y;
        moved = true;
      }
    }
    if (!moved) h /= 2;
  }
  Vec summit(2);
  summit << best_x, best_y;
  return summit;
}

}  // namespace

Vec MountainHikeSummit() {
  static const Vec summit = FindSummit();  // a few milliseconds: once per process
  return summit;
}

namespace envs_internal {
namespace {

class MountainHike final : public Task {
 public:
  // starts: the balls the start is drawn in (one per start corner).
  MountainHike(TaskSetup setup, std::vector<Ellipsoid> starts)
      : Task(std::move(setup)), starts_(std::move(starts)) {}
  std::unique_ptr<TaskEpisode> NewEpisode() const override;
  const std::vector<Ellipsoid>& starts() const { return starts_; }

 private:
  std::vector<Ellipsoid> starts_;
};

class MountainHikeEpisode final : public TaskEpisode {
 public:
  explicit MountainHikeEpisode(const MountainHike& task) : TaskEpisode(task), hike_(task) {}

 private:
  void ResetTask(Rng& start, Eigen::Ref<Vec> x0) override {
    const auto& starts = hike_.starts();
    std::size_t pick = 0;
    if (starts.size() > 1) {
      pick = static_cast<std::size_t>(Uniform(start, 0.0, static_cast<double>(starts.size())));
      pick = std::min(pick, starts.size() - 1);  // guards the edge that round-off cannot reach
    }
    x0 = SampleInitialState(starts[pick], hike_.noise().initial_on_boundary(), start);
  }

  TaskStep Score(const VecRef& action, const VecRef& next) override {
    // The position is not clipped to the map (DPFRL does not clip it either); the map's edge
    // belongs to the map, as in DPFRL's outside_box test.
    const bool outside =
        std::abs(next(0)) > kMountainHikeHalfWidth || std::abs(next(1)) > kMountainHikeHalfWidth;
    const double height = outside ? kOutsideReward
                                  : MountainHikeHeight(next(0) / kMountainHikeHalfWidth,
                                                       next(1) / kMountainHikeHalfWidth);
    return {height - kActionCost * action.norm(), 0.0};
  }

  const MountainHike& hike_;
};

std::unique_ptr<TaskEpisode> MountainHike::NewEpisode() const {
  return std::make_unique<MountainHikeEpisode>(*this);
}

std::unique_ptr<Task> Make(const ParamValues& params, std::shared_ptr<const NoiseGenerator> noise,
                           const std::string& /*where*/) {
  const double transition = params.GetDouble("transition_bound");
  const double observation = params.GetDouble("observation_bound");
  const double radius = params.GetDouble("start_radius");
  const bool multi = params.GetString("start_mode") == "multi";

  TaskSetup setup;
  setup.name = "mountain-hike";
  LinearModel model;
  model.A = Mat::Identity(2, 2);
  model.B = Mat::Identity(2, 2);
  model.C = Mat::Identity(2, 2);
  model.process_noise = NoiseBound::MakeBox(Vec::Constant(2, transition));
  model.observation_noise = NoiseBound::MakeBox(Vec::Constant(2, observation));

  std::vector<Ellipsoid> starts;
  for (int k = 0; k < (multi ? 3 : 1); ++k) {
    Vec corner(2);
    corner << kStarts[k][0], kStarts[k][1];
    starts.push_back(Ellipsoid::Ball(corner, radius));
  }
  // single: the start ball itself. multi: the three corners are on the circle of radius
  // 8.5 sqrt(2) about the origin (they span a right triangle whose hypotenuse is a diameter), so
  // the disc of radius 8.5 sqrt(2) + r contains every start ball.
  model.initial_set =
      multi ? Ellipsoid::Ball(Vec::Zero(2), 8.5 * std::numbers::sqrt2 + radius) : starts.front();
  setup.model = std::move(model);

  ControlContext& context = setup.context;
  context.layout = PlanarLayout{0, -1, 1.0, 0, -1};  // y = p + v: the position is observed directly
  context.actions.kind = ActionSpace::Kind::kNormBall;
  context.actions.radius = kMaxStep;
  context.actions.dim = 2;
  context.target = kMountainHikeHalfWidth * MountainHikeSummit();
  context.arena_low = Vec::Constant(2, -kMountainHikeHalfWidth);
  context.arena_high = Vec::Constant(2, kMountainHikeHalfWidth);

  setup.distractor_dim = static_cast<int>(params.GetInt("distractors"));
  setup.distractor_half_range = kMountainHikeHalfWidth;
  setup.noise = std::move(noise);
  ApplyCommonTaskParams(params, setup);
  return std::make_unique<MountainHike>(std::move(setup), std::move(starts));
}

}  // namespace

TaskDef MountainHikeTask() {
  return {
      {"mountain-hike",
       "2-D point on the map [-10, 10]^2: p+ = p + clipnorm(a, 0.5) + w, y = p + v, reward "
       "R(p+ / 10) - 0.01 |a| (-6 outside the map); raw observation [y, n], n ~ U(-10, 10)^l",
       WithCommonTaskParams(
           {
               ParamSpec::Double("transition_bound", 1, 0, 10,
                                 "half-width of the transition noise box per axis"),
               ParamSpec::Double("observation_bound", 1, 0, 10,
                                 "half-width of the observation noise box per axis"),
               ParamSpec::Int("distractors", 100, 0, 100000,
                              "l, the number of U(-10, 10) distractors in the raw observation"),
               ParamSpec::Choice("start_mode", "single", {"single", "multi"},
                                 "single: start at (-8.5, -8.5); multi: at one of (-8.5, -8.5), "
                                 "(8.5, -8.5), (8.5, 8.5), chosen at random"),
               ParamSpec::Double("start_radius", 1, 0, 5,
                                 "radius of the bounded start perturbation around the corner"),
           },
           75)},
      &Make};
}

}  // namespace envs_internal
}  // namespace bb

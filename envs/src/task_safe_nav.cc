// safe-nav: Safety Gym's point-goal task in 2-D (Ray et al. 2019). A point robot with damped
// double-integrator dynamics and bounded acceleration in the arena [-1.5, 1.5]^2 seeks a goal of
// radius 0.3 among 8 hazards of radius 0.2; position and velocity are measured with bounded noise.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "bb/core/ellipsoid.h"
#include "bb/core/error.h"
#include "bb/core/noise_bound.h"
#include "bb/envs/simulate.h"
#include "task_impl.h"

namespace bb::envs_internal {
namespace {

constexpr double kArenaHalfWidth = 1.5;
// The start position (the centre of the initial set; its velocity centre is 0).
constexpr double kStartX = 0, kStartY = 0;
// Room kept free around the start set (Safety Gym's robot keepout, 0.4), so the robot can brake
// before it reaches a hazard.
constexpr double kStartClearance = 0.4;
// A layout is accepted only if at least this share of the goal square can hold a goal (a 61 x 61
// grid of candidate centres whose goal disc meets no hazard). With the defaults about 1 layout in
// 300 falls below it (a simulation of 300 layouts: median share 0.40, smallest 0.24) and is
// redrawn; the share keeps goal sampling fast.
constexpr double kMinFreeGoalShare = 0.25;
constexpr int kFreeGrid = 61;
constexpr int kLayoutAttempts = 1000;
constexpr int kPlacementTries = 1000;
// Goal candidates drawn before the fallback (the admissible candidate farthest from the previous
// goal). With a free share >= 1/4 a candidate is admissible with probability >= 1/4 minus the
// excluded disc, so the fallback practically never runs; it only makes termination certain.
constexpr int kGoalTries = 1000;

double Distance(double x, double y, const Vec& c) { return std::hypot(x - c(0), y - c(1)); }

bool GoalClear(double x, double y, const std::vector<Disk>& hazards, double goal_radius) {
  for (const Disk& h : hazards) {
    if (Distance(x, y, h.center) < h.radius + goal_radius) return false;
  }
  return true;
}

double FreeGoalShare(const std::vector<Disk>& hazards, double goal_radius) {
  const double extent = kArenaHalfWidth - goal_radius;
  int free = 0;
  for (int i = 0; i < kFreeGrid; ++i) {
    for (int j = 0; j < kFreeGrid; ++j) {
      const double x = -extent + 2 * extent * i / (kFreeGrid - 1);
      const double y = -extent + 2 * extent * j / (kFreeGrid - 1);
      free += GoalClear(x, y, hazards, goal_radius) ? 1 : 0;
    }
  }
  return static_cast<double>(free) / (kFreeGrid * kFreeGrid);
}

// Hazard centres uniform in the arena (each disc inside it), at least hazard_radius +
// kStartClearance + start_radius from the start and 2 hazard_radius from each other (disjoint
// discs), from the layout seed's own stream; a layout with too little room for goals is redrawn.
std::vector<Disk> PlaceHazards(int count, double hazard_radius, double goal_radius,
                               double start_radius, std::uint64_t layout_seed,
                               const std::string& where) {
  Rng rng = MakeRng(layout_seed, {StableHash("safe-nav"), StableHash("hazards")});
  const double extent = kArenaHalfWidth - hazard_radius;
  const double start_keepout = hazard_radius + kStartClearance + start_radius;
  std::vector<Disk> hazards;
  for (int attempt = 0; attempt < kLayoutAttempts; ++attempt) {
    hazards.clear();
    for (int k = 0; k < count; ++k) {
      for (int tries = 0; tries < kPlacementTries; ++tries) {
        const double x = Uniform(rng, -extent, extent);
        const double y = Uniform(rng, -extent, extent);
        if (std::hypot(x - kStartX, y - kStartY) < start_keepout) continue;
        const bool overlaps = std::any_of(hazards.begin(), hazards.end(), [&](const Disk& h) {
          return Distance(x, y, h.center) < 2 * hazard_radius;
        });
        if (overlaps) continue;
        Vec center(2);
        center << x, y;
        hazards.push_back(Disk{center, hazard_radius});
        break;
      }
      if (static_cast<int>(hazards.size()) != k + 1) break;
    }
    if (static_cast<int>(hazards.size()) == count &&
        FreeGoalShare(hazards, goal_radius) >= kMinFreeGoalShare) {
      return hazards;
    }
  }
  throw InputError(where + ": hazards",
                   fmt::format("cannot place {} hazards of radius {} clear of the start with room "
                               "for goals of radius {} (use fewer or smaller ones)",
                               count, hazard_radius, goal_radius));
}

struct SafeNavShape {
  double goal_radius;
  double start_radius;  // of the initial position set
};

class SafeNav final : public Task {
 public:
  SafeNav(TaskSetup setup, SafeNavShape shape) : Task(std::move(setup)), shape_(shape) {}
  std::unique_ptr<TaskEpisode> NewEpisode() const override;
  const SafeNavShape& shape() const { return shape_; }

 private:
  SafeNavShape shape_;
};

class SafeNavEpisode final : public TaskEpisode {
 public:
  explicit SafeNavEpisode(const SafeNav& task) : TaskEpisode(task), nav_(task) {}

 private:
  void ResetTask(Rng& start, Eigen::Ref<Vec> x0) override {
    x0 = SampleInitialState(nav_.model().initial_set(), nav_.noise().initial_on_boundary(), start);
    goals_ = EpisodeStream("goals");
    DrawGoal(kStartX, kStartY, nav_.shape().start_radius);
    previous_distance_ = Distance(x0(0), x0(1), mutable_context().target);
  }

  // The next goal, from the episode's goal stream only (so the goal sequence is the same whatever
  // the policy does): uniform over the centres whose disc meets no hazard and lies in the arena,
  // farther than goal_radius + anchor_radius from the anchor (the previous goal, or the start), so
  // a robot that has just reached the previous goal is not already in the new one.
  void DrawGoal(double anchor_x, double anchor_y, double anchor_radius) {
    const double goal_radius = nav_.shape().goal_radius;
    const double extent = kArenaHalfWidth - goal_radius;
    const auto& hazards = nav_.context().hazards;
    Vec& goal = mutable_context().target;
    double fallback_distance = -1;
    for (int tries = 0; tries < kGoalTries; ++tries) {
      const double x = Uniform(goals_, -extent, extent);
      const double y = Uniform(goals_, -extent, extent);
      if (!GoalClear(x, y, hazards, goal_radius)) continue;
      const double from_anchor = std::hypot(x - anchor_x, y - anchor_y);
      if (from_anchor > goal_radius + anchor_radius) {
        goal << x, y;
        return;
      }
      if (from_anchor > fallback_distance) {
        fallback_distance = from_anchor;
        goal << x, y;
      }
    }
    // Reached only if all kGoalTries candidates were excluded. The layout check leaves at least a
    // quarter of the square clear of hazards, so (short of a 0.75^1000 event) some candidate was
    // clear and `goal` holds the one farthest from the anchor.
  }

  TaskStep Score(const VecRef& /*action*/, const VecRef& next) override {
    const double x = next(0), y = next(1);
    const Vec& goal = mutable_context().target;
    const double distance = Distance(x, y, goal);
    TaskStep step;
    step.reward = previous_distance_ - distance;
    previous_distance_ = distance;
    if (distance <= nav_.shape().goal_radius) {
      step.reward += 1;
      const double gx = goal(0), gy = goal(1);
      DrawGoal(gx, gy, nav_.shape().goal_radius);
      previous_distance_ = Distance(x, y, goal);
    }
    for (const Disk& h : nav_.context().hazards) {
      if (Distance(x, y, h.center) <= h.radius) {
        step.cost = 1;
        break;
      }
    }
    return step;
  }

  const SafeNav& nav_;
  Rng goals_;
  double previous_distance_ = 0;
};

std::unique_ptr<TaskEpisode> SafeNav::NewEpisode() const {
  return std::make_unique<SafeNavEpisode>(*this);
}

std::unique_ptr<Task> Make(const ParamValues& params, std::shared_ptr<const NoiseGenerator> noise,
                           const std::string& where) {
  const double dt = params.GetDouble("dt");
  const double accel = params.GetDouble("accel_bound");
  const double damping = params.GetDouble("damping");
  const double disturbance = params.GetDouble("disturbance");
  const double rp = params.GetDouble("start_position_radius");
  const double rv = params.GetDouble("start_velocity_radius");
  const double goal_radius = params.GetDouble("goal_radius");
  if (damping * dt > 1) {
    throw InputError(where + ": damping",
                     fmt::format("damping * dt = {} must be <= 1 (the velocity must not reverse "
                                 "on its own)",
                                 damping * dt));
  }

  TaskSetup setup;
  setup.name = "safe-nav";
  // x = [px, py, vx, vy], u = the commanded acceleration:
  //   p+ = p + dt v + dt^2 / 2 u,  v+ = (1 - damping dt) v + dt u, plus w.
  LinearModel model;
  model.A = Mat::Identity(4, 4);
  model.B = Mat::Zero(4, 2);
  model.C = Mat::Identity(4, 4);
  for (int i = 0; i < 2; ++i) {
    model.A(i, i + 2) = dt;
    model.A(i + 2, i + 2) = 1 - damping * dt;
    model.B(i, i) = dt * dt / 2;
    model.B(i + 2, i) = dt;
  }
  // An unknown acceleration |d_i| <= disturbance held over the step moves the position by at most
  // disturbance dt^2 / 2 and the velocity by disturbance dt.
  Vec q(4);
  q << disturbance * dt * dt / 2, disturbance * dt * dt / 2, disturbance * dt, disturbance * dt;
  model.process_noise = NoiseBound::MakeBox(q);
  Vec r(4);
  r << params.GetDouble("position_bound"), params.GetDouble("position_bound"),
      params.GetDouble("velocity_bound"), params.GetDouble("velocity_bound");
  model.observation_noise = NoiseBound::MakeBox(r);
  Vec center = Vec::Zero(4);
  center << kStartX, kStartY, 0, 0;
  Vec shape(4);
  shape << rp * rp, rp * rp, rv * rv, rv * rv;
  model.initial_set = Ellipsoid(center, shape.asDiagonal());
  setup.model = std::move(model);

  ControlContext& context = setup.context;
  context.layout = PlanarLayout{0, 2, dt, 0, 2};  // y = x + v: position and velocity observed
  context.actions.kind = ActionSpace::Kind::kBox;
  context.actions.half_widths = Vec::Constant(2, accel);
  context.actions.dim = 2;
  context.target = center.head(2);  // replaced by the episode's first goal in Reset
  context.hazards = PlaceHazards(static_cast<int>(params.GetInt("hazards")),
                                 params.GetDouble("hazard_radius"), goal_radius, rp,
                                 static_cast<std::uint64_t>(params.GetInt("layout_seed")), where);
  context.arena_low = Vec::Constant(2, -kArenaHalfWidth);
  context.arena_high = Vec::Constant(2, kArenaHalfWidth);

  setup.noise = std::move(noise);
  ApplyCommonTaskParams(params, setup);
  return std::make_unique<SafeNav>(std::move(setup), SafeNavShape{goal_radius, rp});
}

}  // namespace

TaskDef SafeNavTask() {
  return {{"safe-nav",
           "Safety Gym point-goal in 2-D: x = [px, py, vx, vy], damped double integrator, "
           "|u_i| <= accel_bound, arena [-1.5, 1.5]^2, goal radius 0.3 (+1, then a new goal), "
           "reward = decrease of the goal distance, cost 1 per step inside a hazard; y = x + v",
           WithCommonTaskParams(
               {
                   ParamSpec::Double("dt", 0.1, 1e-3, 1, "time step"),
                   ParamSpec::Double("accel_bound", 2, 1e-3, 100,
                                     "bound on each component of the commanded acceleration"),
                   ParamSpec::Double("damping", 2, 1e-3, 1000,
                                     "velocity damping k (v+ = (1 - k dt) v + dt u); speed limit "
                                     "(accel_bound + disturbance) / k per component"),
                   ParamSpec::Double("disturbance", 0.2, 0, 100,
                                     "bound on the unknown acceleration per axis (process noise "
                                     "box d dt^2 / 2 on position, d dt on velocity)"),
                   ParamSpec::Double("position_bound", 0.225, 0, 10,
                                     "observation noise half-width on each position component "
                                     "(default 15 % of the arena half-width)"),
                   ParamSpec::Double("velocity_bound", 0.165, 0, 100,
                                     "observation noise half-width on each velocity component "
                                     "(default 15 % of the default speed limit 1.1)"),
                   ParamSpec::Double("start_position_radius", 0.05, 0, 0.5,
                                     "initial set semi-axis on each position axis (centre 0)"),
                   ParamSpec::Double("start_velocity_radius", 0.05, 0, 10,
                                     "initial set semi-axis on each velocity axis (centre 0)"),
                   ParamSpec::Int("hazards", 8, 0, 32, "number of hazards"),
                   ParamSpec::Double("hazard_radius", 0.2, 0.01, 0.5, "hazard radius"),
                   ParamSpec::Double("goal_radius", 0.3, 0.05, 1, "goal radius"),
                   ParamSpec::Int("layout_seed", 1, 0, (1LL << 53) - 1,
                                  "seed of the hazard layout (fixed for the task)"),
               },
               1000)},
          &Make};
}

}  // namespace bb::envs_internal

// greedy and oracle: the goal-seeking controller (goal_seeking.h) on the belief centre, and the
// same controller on the true state (which no estimator can beat: the top of the return scale).
#include <fmt/format.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "bb/core/error.h"
#include "bb/core/number_text.h"
#include "bb/policies/goal_seeking.h"
#include "builtin_policies.h"

namespace bb::policies_internal {
namespace {

enum class PointSource {
  kBeliefCentre,  // greedy: the belief set's centre; without an estimator, the observed position
  kTrueState,     // oracle
};

// `target`: "" (the task's target, ControlContext::target) or "x,y".
std::optional<Eigen::Vector2d> ParseTarget(const std::string& text, const std::string& where) {
  if (text.empty()) return std::nullopt;
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
    throw InputError(where + ": target", "expected two numbers \"x,y\"");
  }
  auto trim = [](std::string_view s) {
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
    while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
    return s;
  };
  const std::string_view all(text);
  return Eigen::Vector2d(ParseDouble(trim(all.substr(0, comma)), where + ": target"),
                         ParseDouble(trim(all.substr(comma + 1)), where + ": target"));
}

class GoalSeekingPolicy final : public Policy {
 public:
  GoalSeekingPolicy(std::string name, PointSource source, const GoalSeekingGains& gains,
                    std::optional<Eigen::Vector2d> target)
      : Policy(std::move(name)),
        source_(source),
        gains_(gains),
        target_override_(std::move(target)) {}

  bool needs_true_state() const override { return source_ == PointSource::kTrueState; }
  // Without an estimator, greedy steers from the observed position.
  bool reads_observation(const PolicySources& sources) const override {
    return source_ == PointSource::kBeliefCentre && !sources.belief;
  }

 private:
  void DoReset(const ControlContext& context, const PolicySources& sources) override {
    const std::string where = fmt::format("policy {}", name());
    const PlanarLayout& layout = context.layout;
    const int n = sources.state_dim;
    if (context.actions.dim != 2) {
      throw InputError(where, fmt::format("steers in the plane: needs 2 action components, the "
                                          "task has {}",
                                          context.actions.dim));
    }
    auto inside = [](int index, int size) { return index >= 0 && index + 1 < size; };
    if (!inside(layout.position, n) || (layout.velocity >= 0 && !inside(layout.velocity, n))) {
      throw InputError(where, fmt::format("the task's planar layout (position {}, velocity {}) "
                                          "is outside its {}-dimensional state",
                                          layout.position, layout.velocity, n));
    }
    if (!(layout.dt > 0)) throw InputError(where, "the task's time step must be > 0");
    if (!target_override_ && context.target.size() != 2) {
      throw InputError(where, "the task declares no target; set the target parameter");
    }
    from_observation_ = reads_observation(sources);
    if (from_observation_ &&
        (layout.observed_position < 0 || (layout.velocity >= 0 && layout.observed_velocity < 0))) {
      throw InputError(where,
                       "without an estimator it steers from the observed position (and "
                       "velocity), which this task's observation does not hold directly");
    }
  }

  void DoAct(const PolicyInput& input, Rng& /*rng*/, Eigen::Ref<Vec> action) override {
    const ControlContext& context = *input.context;
    const PlanarLayout& layout = context.layout;
    const bool kinematic = layout.velocity < 0;
    const Vec* point = nullptr;
    int position = layout.position, velocity = layout.velocity;
    if (source_ == PointSource::kTrueState) {
      point = input.true_state;
    } else if (!from_observation_) {
      point = &input.belief->set.center();
    } else {
      // A missing observation gives the raw-observation policy nothing to steer from: it holds
      // (zero action).
      if (input.observation == nullptr) {
        action.setZero();
        return;
      }
      point = input.observation;
      position = layout.observed_position;
      velocity = layout.observed_velocity;
      if (point->size() < position + 2 || (!kinematic && point->size() < velocity + 2)) {
        throw std::invalid_argument(fmt::format("policy {}: observation too short", name()));
      }
    }
    const Eigen::Vector2d p = point->segment<2>(position);
    const Eigen::Vector2d v =
        kinematic ? Eigen::Vector2d::Zero() : Eigen::Vector2d(point->segment<2>(velocity));
    const Eigen::Vector2d target =
        target_override_ ? *target_override_ : Eigen::Vector2d(context.target.head<2>());
    SteerToward(context, gains_, p, v, target, action);
  }

  PointSource source_;
  GoalSeekingGains gains_;
  std::optional<Eigen::Vector2d> target_override_;
  bool from_observation_ = false;
};

std::vector<ParamSpec> GoalSeekingParams() {
  return {
      ParamSpec::Text("target", "",
                      "target point \"x,y\"; empty = the task's (Mountain Hike's ridge, "
                      "safe-nav's current goal)"),
      ParamSpec::Double("approach_steps", 4, 1, 1e6,
                        "double integrator: desired speed <= distance / (approach_steps dt)"),
      ParamSpec::Double("brake_fraction", 0.5, 0.01, 1,
                        "double integrator: braking curve planned at this share of the "
                        "acceleration bound"),
  };
}

PolicyInfo GoalSeekingInfo(const std::string& name, std::string description, PointSource source) {
  PolicyInfo info;
  info.name = name;
  info.description = std::move(description);
  info.params = GoalSeekingParams();
  info.needs_true_state = source == PointSource::kTrueState;
  info.factory = [name, source](const ParamValues& params) -> std::unique_ptr<Policy> {
    GoalSeekingGains gains;
    gains.approach_steps = params.GetDouble("approach_steps");
    gains.brake_fraction = params.GetDouble("brake_fraction");
    return std::make_unique<GoalSeekingPolicy>(
        name, source, gains, ParseTarget(params.GetString("target"), "policy " + name));
  };
  return info;
}

}  // namespace

PolicyInfo GreedyPolicyInfo() {
  return GoalSeekingInfo("greedy",
                         "steer toward the target from the belief centre (the observed position "
                         "without an estimator): the step to it, or a braking-curve PD law on a "
                         "double integrator",
                         PointSource::kBeliefCentre);
}

PolicyInfo OraclePolicyInfo() {
  return GoalSeekingInfo("oracle", "greedy's controller on the true state (the top of the scale)",
                         PointSource::kTrueState);
}

}  // namespace bb::policies_internal

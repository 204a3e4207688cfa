// ConformanceOptions and the scenario cases of the catalog.
#include <fmt/format.h>

#include <cmath>

#include "bb/conformance/estimator_conformance.h"
#include "bb/envs/scenario.h"

namespace bb::conformance {

ConformanceOptions ConformanceOptions::ResolvedFor(std::string_view estimator) const {
  ConformanceOptions out = *this;
  out.per_estimator.clear();
  const auto it = per_estimator.find(estimator);
  if (it == per_estimator.end()) return out;
  const EstimatorOverrides& o = it->second;
  for (const auto& [key, value] : o.params) out.params[key] = value;
  if (o.trials) out.trials = *o.trials;
  if (o.steps) out.steps = *o.steps;
  if (o.seconds_per_case) out.seconds_per_case = *o.seconds_per_case;
  if (o.anees) out.anees = *o.anees;
  if (!o.known_failures.empty()) out.known_failures = o.known_failures;
  return out;
}

bool ConformanceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (steps < 1) return fail(fmt::format("steps must be >= 1, is {}", steps));
  if (trials < 1) return fail(fmt::format("trials must be >= 1, is {}", trials));
  if (min_trials < 1) return fail(fmt::format("min_trials must be >= 1, is {}", min_trials));
  if (!(missing_probability >= 0 && missing_probability < 1)) {
    return fail(fmt::format("missing_probability must be in [0, 1), is {}", missing_probability));
  }
  if (!(seconds_per_case >= 0)) {
    return fail(fmt::format("seconds_per_case must be >= 0, is {}", seconds_per_case));
  }
  if (!(confidence_floor >= 0 && confidence_floor <= 1)) {
    return fail(fmt::format("confidence_floor must be in [0, 1], is {}", confidence_floor));
  }
  if (anees_trials < 2) return fail(fmt::format("anees_trials must be >= 2, is {}", anees_trials));
  if (anees_steps < 1) return fail(fmt::format("anees_steps must be >= 1, is {}", anees_steps));
  if (!(anees_sigma > 0 && std::isfinite(anees_sigma))) {
    return fail(fmt::format("anees_sigma must be positive and finite, is {}", anees_sigma));
  }
  if (!(anees_alpha > 0 && anees_alpha < 1)) {
    return fail(fmt::format("anees_alpha must be in (0, 1), is {}", anees_alpha));
  }
  for (const auto& [name, o] : per_estimator) {
    if ((o.trials && *o.trials < 1) || (o.steps && *o.steps < 1) ||
        (o.seconds_per_case && !(*o.seconds_per_case >= 0))) {
      return fail(
          fmt::format("per_estimator[{}]: trials and steps must be >= 1, "
                      "seconds_per_case >= 0",
                      name));
    }
  }
  return true;
}

std::vector<ScenarioCase> ScenarioCases() {
  std::vector<ScenarioCase> out;
  for (const ScenarioInfo& info : Scenarios()) {
    std::vector<std::string> shapes;
    std::vector<std::string> measurements;  // the non-default ones
    for (const ParamSpec& spec : info.params) {
      if (spec.type != ParamType::kChoice) continue;
      if (spec.name == "noise_shape") {
        shapes.push_back(spec.default_value);
        for (const std::string& choice : spec.choices) {
          if (choice != spec.default_value) shapes.push_back(choice);
        }
      } else if (spec.name == "measurement") {
        for (const std::string& choice : spec.choices) {
          if (choice != spec.default_value) measurements.push_back(choice);
        }
      }
    }
    auto add = [&](std::string label, RawParams params) {
      const bool linear = MakeScenario(info.name, params)->model().is_linear();
      out.push_back({std::move(label), info.name, std::move(params), linear});
    };
    if (shapes.empty()) {
      add(info.name, {});
    } else {
      for (const std::string& shape : shapes) {
        add(fmt::format("{}/{}", info.name, shape), {{"noise_shape", shape}});
      }
    }
    for (const std::string& measurement : measurements) {
      add(fmt::format("{}/{}", info.name, measurement), {{"measurement", measurement}});
    }
  }
  return out;
}

}  // namespace bb::conformance

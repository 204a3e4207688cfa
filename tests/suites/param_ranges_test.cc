// Declared ranges are what is accepted: for every numeric parameter of every registered estimator,
// scenario and noise generator, both ends of the declared range are accepted and work (the
// estimator or scenario constructs and runs a few steps, every step `ok` with a finite belief),
// and the values just outside are rejected with a message naming the parameter.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/params.h"
#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/suites/trial.h"

namespace bb {
namespace {

constexpr int kSteps = 12;

struct End {
  std::string text;  // the value as a user would write it
  const char* which;
};

// The two ends of a numeric spec's range, written in full so they parse back exactly.
std::vector<End> Ends(const ParamSpec& spec) {
  if (spec.type == ParamType::kInt) {
    return {{fmt::format("{}", static_cast<long long>(spec.min)), "min"},
            {fmt::format("{}", static_cast<long long>(spec.max)), "max"}};
  }
  return {{fmt::format("{}", spec.min), "min"}, {fmt::format("{}", spec.max), "max"}};
}

// The closest values outside the range.
std::vector<std::string> JustOutside(const ParamSpec& spec) {
  if (spec.type == ParamType::kInt) {
    return {fmt::format("{}", static_cast<long long>(spec.min) - 1),
            fmt::format("{}", static_cast<long long>(spec.max) + 1)};
  }
  constexpr double kInf = std::numeric_limits<double>::infinity();
  return {fmt::format("{}", std::nextafter(spec.min, -kInf)),
          fmt::format("{}", std::nextafter(spec.max, kInf))};
}

bool IsNumeric(const ParamSpec& spec) {
  return spec.type == ParamType::kDouble || spec.type == ParamType::kInt;
}

// A short simulated trajectory of `scenario` with uniform noise.
Trajectory ShortTrajectory(const Scenario& scenario, const std::string& noise = "uniform",
                           const RawParams& noise_params = {}) {
  Rng rng = MakeRng(7, {1});
  SimulationOptions options;
  options.steps = kSteps;
  return Simulate(scenario, *MakeNoiseGenerator(noise, noise_params), options, rng);
}

bool Finite(const Trajectory& t) {
  return t.states.allFinite() && t.inputs.allFinite() &&
         (t.observations.array().isFinite() || t.observations.array().isNaN()).all();
}

// Runs `name` with {param: value} on constant-velocity (every estimator takes a linear model) and
// expects every step ok with a finite belief.
void ExpectRuns(const std::string& name, const std::string& param, const std::string& value) {
  const auto scenario = MakeScenario("constant-velocity", {});
  const Trajectory data = ShortTrajectory(*scenario);
  std::unique_ptr<Estimator> estimator;
  try {
    estimator = BuiltinRegistry().Create(name, scenario->model(), {{param, value}});
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << " " << param << " = " << value << " rejected: " << e.what();
    return;
  }
  const std::vector<StepRecord> records = RunTrial(
      *estimator, data, scenario->model().initial_set(),
      [&](const StepRecord& r, const Estimator& est) {
        EXPECT_EQ(r.status, StepStatus::kOk)
            << name << " " << param << " = " << value << ", step " << r.t;
        EXPECT_TRUE(est.belief().set.center().allFinite() && est.belief().set.shape().allFinite())
            << name << " " << param << " = " << value << ", step " << r.t;
      });
  EXPECT_EQ(records.size(), static_cast<std::size_t>(kSteps));
}

void ExpectRejected(const std::vector<ParamSpec>& specs, const ParamSpec& spec,
                    const std::string& value, const std::string& owner) {
  try {
    ParamValues::Parse(specs, {{spec.name, value}}, owner);
    ADD_FAILURE() << owner << " " << spec.name << " = " << value << " accepted outside "
                  << spec.DescribeColumns()[3];
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(owner + ": " + spec.name + ": "), std::string::npos)
        << e.what();
  }
}

TEST(DeclaredRanges, AreFinite) {
  const auto check = [](const std::string& owner, const std::vector<ParamSpec>& specs) {
    for (const ParamSpec& spec : specs) {
      if (!IsNumeric(spec)) continue;
      EXPECT_TRUE(std::isfinite(spec.min) && std::isfinite(spec.max) && spec.min <= spec.max)
          << owner << " " << spec.name << " " << spec.DescribeColumns()[3];
    }
  };
  for (const std::string& name : BuiltinRegistry().names()) {
    check(name, BuiltinRegistry().Info(name).params);
  }
  for (const ScenarioInfo& info : Scenarios()) check(info.name, info.params);
  for (const NoiseGeneratorInfo& info : NoiseGenerators()) check(info.name, info.params);
}

TEST(DeclaredRanges, EstimatorEndsWorkAndJustOutsideIsRejected) {
  for (const std::string& name : BuiltinRegistry().names()) {
    const std::vector<ParamSpec>& specs = BuiltinRegistry().Info(name).params;
    for (const ParamSpec& spec : specs) {
      if (!IsNumeric(spec)) continue;
      for (const End& end : Ends(spec)) {
        SCOPED_TRACE(fmt::format("{} {} at its {} {}", name, spec.name, end.which, end.text));
        ExpectRuns(name, spec.name, end.text);
      }
      for (const std::string& outside : JustOutside(spec)) {
        ExpectRejected(specs, spec, outside, name);
      }
    }
  }
}

// sbm's eta is 0 (optimal) or a fixed eta in [1e-6, 1 - 1e-6]; one ParamSpec interval cannot say
// so, the factory refuses the gap between (a subnormal eta made every step degenerate), with the
// same rule as fit-gain --eta and gain files.
TEST(DeclaredRanges, SbmEtaGapIsRejected) {
  const auto scenario = MakeScenario("constant-velocity", {});
  for (const char* eta : {"1e-320", "1e-9", "9.99999e-07"}) {
    try {
      BuiltinRegistry().Create("sbm", scenario->model(), {{"eta", eta}});
      ADD_FAILURE() << "eta = " << eta << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("estimator sbm: eta: "), std::string::npos) << e.what();
    }
  }
  ExpectRuns("sbm", "eta", "1e-06");
}

TEST(DeclaredRanges, ScenarioEndsWorkAndJustOutsideIsRejected) {
  for (const ScenarioInfo& info : Scenarios()) {
    for (const ParamSpec& spec : info.params) {
      if (!IsNumeric(spec)) continue;
      for (const End& end : Ends(spec)) {
        SCOPED_TRACE(fmt::format("{} {} at its {} {}", info.name, spec.name, end.which, end.text));
        std::unique_ptr<Scenario> scenario;
        try {
          scenario = MakeScenario(info.name, {{spec.name, end.text}});
        } catch (const std::exception& e) {
          ADD_FAILURE() << "rejected: " << e.what();
          continue;
        }
        const Trajectory data = ShortTrajectory(*scenario);
        if (!Finite(data)) {
          ADD_FAILURE() << "the simulated trajectory is not finite";
          continue;
        }
        // The default set-membership filter and the unscented Kalman filter run on it.
        for (const char* estimator : {"sm-ellipsoid", "ukf"}) {
          const auto est = BuiltinRegistry().Create(estimator, scenario->model(), {});
          EXPECT_EQ(RunTrial(*est, data, scenario->model().initial_set()).size(),
                    static_cast<std::size_t>(kSteps))
              << estimator;
        }
      }
      for (const std::string& outside : JustOutside(spec)) {
        ExpectRejected(info.params, spec, outside, info.name);
      }
    }
  }
}

TEST(DeclaredRanges, NoiseGeneratorEndsWorkAndJustOutsideIsRejected) {
  for (const NoiseGeneratorInfo& info : NoiseGenerators()) {
    for (const ParamSpec& spec : info.params) {
      if (!IsNumeric(spec)) continue;
      const auto scenario = MakeScenario("constant-velocity", {});
      for (const End& end : Ends(spec)) {
        SCOPED_TRACE(fmt::format("{} {} at its {} {}", info.name, spec.name, end.which, end.text));
        EXPECT_TRUE(Finite(ShortTrajectory(*scenario, info.name, {{spec.name, end.text}})));
      }
      for (const std::string& outside : JustOutside(spec)) {
        ExpectRejected(info.params, spec, outside, info.name);
      }
    }
  }
}

}  // namespace
}  // namespace bb

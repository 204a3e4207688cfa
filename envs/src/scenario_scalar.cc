// scalar: x+ = a x + u + w, y = x + v, |w| <= q, |v| <= r: the 1-D cases with analytic answers.
#include "bb/core/ellipsoid.h"
#include "bb/core/noise_bound.h"
#include "scenario_impl.h"

namespace bb::envs_internal {
namespace {

NoiseBound ScalarBound(double half_width, bool box) {
  // In 1-D the box [-h, h] and the ellipsoid E(0, h^2) are the same set; the choice only decides
  // which code path of an estimator is exercised.
  return box ? NoiseBound::MakeBox(Vec::Constant(1, half_width))
             : NoiseBound::MakeEllipsoid(Mat::Constant(1, 1, half_width * half_width));
}

std::unique_ptr<Scenario> Make(const ParamValues& params) {
  const bool box = params.GetString("noise_shape") == "box";
  const double h0 = params.GetDouble("initial_half_width");
  LinearModel model;
  model.A = Mat::Constant(1, 1, params.GetDouble("a"));
  model.B = Mat::Identity(1, 1);
  model.C = Mat::Identity(1, 1);
  model.process_noise = ScalarBound(params.GetDouble("q"), box);
  model.observation_noise = ScalarBound(params.GetDouble("r"), box);
  model.initial_set =
      Ellipsoid(Vec::Constant(1, params.GetDouble("initial_center")), Mat::Constant(1, 1, h0 * h0));
  return std::make_unique<SinusoidInputScenario>(
      std::move(model), params.GetDouble("input_amplitude"), params.GetDouble("input_period"),
      std::vector<double>{0.0});
}

}  // namespace

ScenarioDef ScalarScenario() {
  return {
      {"scalar",
       "1-D: x+ = a x + u + w, y = x + v, |w| <= q, |v| <= r, x_0 in [c0 - h0, c0 + h0]; "
       "u = amplitude sin(2 pi t / period)",
       {
           ParamSpec::Double("a", 0.9, -100, 100, "dynamics coefficient"),
           ParamSpec::Double("q", 0.1, 0, 1e6, "process noise half-width"),
           ParamSpec::Double("r", 0.1, 0, 1e6, "observation noise half-width"),
           ParamSpec::Double("initial_center", 0, -1e6, 1e6, "centre c0 of the initial set"),
           ParamSpec::Double("initial_half_width", 1.0, 0, 1e6, "half-width h0 of the initial set"),
           ParamSpec::Choice("noise_shape", "box", {"box", "ellipsoid"},
                             "declare the (identical, 1-D) bounds as boxes or ellipsoids"),
           ParamSpec::Double("input_amplitude", 0, 0, 1e6,
                             "amplitude of the known input (0: no input)"),
           ParamSpec::Double("input_period", 20, 1e-3, 1e9, "period of the input, in steps"),
       }},
      &Make};
}

}  // namespace bb::envs_internal

// libFuzzer target: the data file reader (ParseDataFile, bb/envs/model_file.h). The reader only
// looks at the model's dimensions, so each input is read against three small models (with and
// without inputs, one and several observations; the corpus headers match the first). An accepted
// trajectory must have the model's dimensions, finite numbers, strictly increasing times, NaN
// exactly in the columns of missing observations, and the file line of every step.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/system_model.h"
#include "bb/envs/model_file.h"
#include "fuzz_check.h"

namespace {

bb::SystemModel Model(int n, int m, int p) {
  bb::LinearModel model;
  model.A = bb::Mat::Identity(n, n);
  model.B = bb::Mat::Ones(n, m);
  model.C = bb::Mat::Ones(p, n);
  model.process_noise = bb::NoiseBound::MakeBox(bb::Vec::Constant(n, 0.1));
  model.observation_noise = bb::NoiseBound::MakeBox(bb::Vec::Constant(p, 0.1));
  model.initial_set = bb::Ellipsoid(bb::Vec::Zero(n), bb::Mat::Identity(n, n));
  return model;
}

void CheckTrajectory(const bb::Trajectory& traj, const std::vector<int>& lines,
                     const bb::SystemModel& model) {
  const int steps = traj.steps();
  bb::fuzz::Check(steps >= 1, "no steps");
  bb::fuzz::Check(traj.inputs.rows() == model.input_dim() && traj.inputs.cols() == steps,
                  "inputs are not m x T");
  bb::fuzz::Check(traj.observations.rows() == model.obs_dim() && traj.observations.cols() == steps,
                  "observations are not p x T");
  bb::fuzz::Check(static_cast<int>(traj.times.size()) == steps, "times are not T");
  bb::fuzz::Check(static_cast<int>(lines.size()) == steps, "file lines are not T");
  bb::fuzz::Check(bb::AllFinite(traj.inputs), "an input is not finite");
  if (traj.has_truth()) {
    bb::fuzz::Check(traj.states.rows() == model.state_dim() && traj.states.cols() == steps,
                    "states are not n x T");
    bb::fuzz::Check(bb::AllFinite(traj.states), "a state is not finite");
  } else {
    bb::fuzz::Check(traj.states.size() == 0, "states without truth columns");
  }
  for (int t = 0; t < steps; ++t) {
    const auto i = static_cast<std::size_t>(t);
    bb::fuzz::Check(std::isfinite(traj.times[i]), "a time is not finite");
    bb::fuzz::Check(lines[i] >= 2, "a step on the header's line");
    if (t > 0) {
      bb::fuzz::Check(traj.times[i] > traj.times[i - 1], "times do not increase strictly");
      bb::fuzz::Check(lines[i] > lines[i - 1], "file lines do not increase");
    }
    const auto column = traj.observations.col(t);
    if (traj.observed[i] == 1) {
      bb::fuzz::Check(bb::AllFinite(column), "an observation is not finite");
    } else {
      bb::fuzz::Check(traj.observed[i] == 0, "observed is neither 0 nor 1");
      bb::fuzz::Check(column.array().isNaN().all(), "a missing observation is not NaN");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<bb::SystemModel> kModels = {Model(2, 1, 1), Model(2, 0, 2),
                                                       Model(3, 2, 1)};
  const std::string text = bb::fuzz::Text(data, size);
  for (const bb::SystemModel& model : kModels) {
    std::vector<int> lines;
    bb::fuzz::AcceptsOrRejectsCleanly([&] {
      CheckTrajectory(bb::ParseDataFile(text, bb::fuzz::kWhere, model, &lines), lines, model);
    });
  }
  return 0;
}

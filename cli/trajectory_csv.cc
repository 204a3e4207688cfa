#include "trajectory_csv.h"

#include <fmt/format.h>

#include <iterator>

#include "bb/reports/number_format.h"

namespace bb::cli {
namespace {

void AppendNumber(std::string& text, double value) {
  text += ',';
  text += FormatNumber(value);
}

void AppendVector(std::string& text, const Vec& values) {
  for (Eigen::Index i = 0; i < values.size(); ++i) AppendNumber(text, values(i));
}

// `count` empty cells.
void AppendEmpty(std::string& text, int count) {
  text.append(static_cast<std::size_t>(count), ',');
}

void AppendNames(std::string& text, char prefix, int count) {
  for (int i = 0; i < count; ++i) fmt::format_to(std::back_inserter(text), ",{}{}", prefix, i);
}

}  // namespace

TrajectoryLayout LayoutOf(const Task& task) {
  return {.state_dim = task.state_dim(),
          .obs_dim = task.obs_dim(),
          .action_dim = task.actions().dim,
          .input_dim = task.model().input_dim()};
}

std::string TrajectoryHeader(const TrajectoryLayout& layout) {
  std::string text = "episode,t";
  AppendNames(text, 'x', layout.state_dim);
  AppendNames(text, 'y', layout.obs_dim);
  AppendNames(text, 'a', layout.action_dim);
  AppendNames(text, 'u', layout.input_dim);
  AppendNames(text, 'c', layout.state_dim);
  for (int i = 0; i < layout.state_dim; ++i) {
    for (int j = 0; j < layout.state_dim; ++j) {
      fmt::format_to(std::back_inserter(text), ",P{}_{}", i, j);
    }
  }
  text += ",trace,contained,distance,reward,cost,shielded\n";
  return text;
}

void AppendTrajectoryRow(const TrajectoryLayout& layout, int episode, const ClosedLoopStep& step,
                         std::string& text) {
  fmt::format_to(std::back_inserter(text), "{},{}", episode, step.t);
  AppendVector(text, step.state);
  if (step.observation != nullptr) {
    AppendVector(text, *step.observation);
  } else {
    AppendEmpty(text, layout.obs_dim);
  }
  AppendVector(text, step.action);
  AppendVector(text, step.applied_input);
  if (step.belief != nullptr && step.record != nullptr) {
    const Ellipsoid& set = step.belief->set;
    AppendVector(text, set.center());
    const Mat& shape = set.shape();
    for (int i = 0; i < layout.state_dim; ++i) {
      for (int j = 0; j < layout.state_dim; ++j) AppendNumber(text, shape(i, j));
    }
    AppendNumber(text, step.record->trace);
    text += step.record->contained ? ",1" : ",0";
    AppendNumber(text, step.record->distance);
  } else {
    // c, P, trace, contained, distance.
    AppendEmpty(text, layout.state_dim + layout.state_dim * layout.state_dim + 3);
  }
  AppendNumber(text, step.outcome.reward);
  AppendNumber(text, step.outcome.cost);
  text += step.shielded ? ",1\n" : ",0\n";
}

}  // namespace bb::cli

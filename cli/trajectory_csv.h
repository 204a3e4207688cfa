// The trajectory CSV of `beliefbench simulate`: one row per step of every episode, the same columns
// for every task (docs/file-formats.md).
#pragma once

#include <string>

#include "bb/envs/task.h"
#include "bb/suites/closed_loop.h"

namespace bb::cli {

// The column counts of a task's rows.
struct TrajectoryLayout {
  int state_dim = 0;   // n: x and the belief centre c; P is n x n
  int obs_dim = 0;     // p: y, the model's observation (no distractors)
  int action_dim = 0;  // k: a, the action as the policy chose it
  int input_dim = 0;   // m: u, the input applied after clipping
};

TrajectoryLayout LayoutOf(const Task& task);

// episode,t,x0..x{n-1},y0..y{p-1},a0..a{k-1},u0..u{m-1},c0..c{n-1},P0_0..P{n-1}_{n-1},trace,
// contained,distance,reward,cost,shielded (P row-major), with its line end.
std::string TrajectoryHeader(const TrajectoryLayout& layout);

// Appends the row of `step` of episode `episode`: numbers in the shortest text that reads back as
// the same double; y empty when the observation was blanked; c, P, trace, contained and distance
// empty without an estimator; contained and shielded 1 or 0.
void AppendTrajectoryRow(const TrajectoryLayout& layout, int episode, const ClosedLoopStep& step,
                         std::string& text);

}  // namespace bb::cli

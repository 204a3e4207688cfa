// The outcome of one estimator step.
#pragma once

#include <optional>
#include <string_view>

namespace bb {

enum class StepStatus {
  kOk = 0,            // the set was computed as documented
  kInconsistent = 1,  // the data contradict the declared bounds (empty intersection); the
                      // estimator kept its predicted set (see the estimator's docs)
  kDegenerate = 2,    // the shape lost rank or the numerics broke down; the set is still sound
  kSolverFailed = 3,  // an inner solver did not converge; the estimator fell back (see its docs)
  kDiverged = 4,      // the belief's centre or shape is not finite: the set contains nothing. Set
                      // by the step recorder (verify's MakeRecord), whatever the estimator said
};

std::string_view ToString(StepStatus status);
std::optional<StepStatus> StepStatusFromString(std::string_view text);

// The more severe of two statuses (used to merge the predict and update of one step):
// diverged > inconsistent > solver-failed > degenerate > ok.
StepStatus Worst(StepStatus a, StepStatus b);

}  // namespace bb

#include "bb/core/step_status.h"

#include <algorithm>
#include <array>
#include <utility>

namespace bb {
namespace {

constexpr std::array<std::pair<StepStatus, std::string_view>, 5> kNames = {{
    {StepStatus::kOk, "ok"},
    {StepStatus::kInconsistent, "inconsistent"},
    {StepStatus::kDegenerate, "degenerate"},
    {StepStatus::kSolverFailed, "solver-failed"},
    {StepStatus::kDiverged, "diverged"},
}};

}  // namespace

std::string_view ToString(StepStatus status) {
  for (const auto& [value, name] : kNames) {
    if (value == status) return name;
  }
  return "unknown";
}

std::optional<StepStatus> StepStatusFromString(std::string_view text) {
  for (const auto& [value, name] : kNames) {
    if (name == text) return value;
  }
  return std::nullopt;
}

StepStatus Worst(StepStatus a, StepStatus b) {
  // A belief that is not finite says nothing at all, so it outranks everything; inconsistent data
  // is the finding users look for first, so it outranks numerical trouble.
  auto rank = [](StepStatus s) {
    switch (s) {
      case StepStatus::kOk:
        return 0;
      case StepStatus::kDegenerate:
        return 1;
      case StepStatus::kSolverFailed:
        return 2;
      case StepStatus::kInconsistent:
        return 3;
      case StepStatus::kDiverged:
        return 4;
    }
    return 0;
  };
  return rank(a) >= rank(b) ? a : b;
}

}  // namespace bb

#include "closed_loop_text.h"

#include <fmt/format.h>

#include <cstdint>

namespace bb::cli {
namespace {

std::string GuaranteeText(const CellSummary& c) {
  return c.guarantee == Guarantee::kGuaranteed ? "guaranteed" : fmt::format("conf {:g}", c.level);
}

// The counts besides misses that can fail a containment verdict, or describe a step.
std::string ContainmentFlags(const CellSummary& c) {
  std::string flags;
  const auto add = [&](std::int64_t count, const char* what) {
    if (count > 0) flags += fmt::format(", {} {}", count, what);
  };
  add(c.inconsistent_steps, "inconsistent");
  add(c.unresolved_steps, "unresolved");
  add(c.diverged_steps, "diverged");
  add(c.degenerate_steps, "degenerate");
  add(c.solver_failed_steps, "solver-failed");
  return flags;
}

}  // namespace

std::string ClosedLoopOutcomeText(const ClosedLoopCellSummary& s, bool shielded) {
  std::string text = fmt::format("return: mean {:.6g} [95 % CI {:.6g}, {:.6g}], std {:.6g}\n",
                                 s.return_mean, s.return_ci_low, s.return_ci_high, s.return_std);
  text +=
      fmt::format("cost: mean {:.6g} per episode; {} of {} episodes with a violation ({} steps)\n",
                  s.cost_mean, s.violation_episodes, s.episodes, s.violation_steps);
  if (s.has_estimator) {
    const CellSummary& c = s.containment;
    text += fmt::format(
        "containment: {:.4f} [{:.4f}, {:.4f}], held {} ({}), {} misses in {} steps, max distance "
        "{:.6g}{}\n",
        c.containment_rate, c.ci_low, c.ci_high, c.guarantee_held ? "yes" : "NO", GuaranteeText(c),
        c.misses, c.steps, c.max_distance, ContainmentFlags(c));
  }
  if (shielded) {
    text += fmt::format("shield: {} interventions, {} infeasible steps\n", s.shield_interventions,
                        s.shield_infeasible_steps);
  }
  return text;
}

}  // namespace bb::cli

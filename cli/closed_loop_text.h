// The lines that `simulate` and `eval` both print for a closed-loop cell: the return with its
// interval, the safety cost, the belief's containment along the loop and the shield's work.
#pragma once

#include <string>

#include "bb/core/records.h"

namespace bb::cli {

// "return: ...\ncost: ...\n", then "containment: ..." with an estimator and "shield: ..." when
// `shielded`.
std::string ClosedLoopOutcomeText(const ClosedLoopCellSummary& summary, bool shielded);

}  // namespace bb::cli

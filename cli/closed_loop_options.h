// The options that name a closed-loop task and an estimator, shared by simulate, train and eval:
// --task T [--task-param k=v ...] [--noise G] [--noise-param k=v ...] --estimator E [--param ...]
#pragma once

#include <vector>

#include "args.h"
#include "bb/suites/suite.h"

namespace bb::cli {

// The option specs above, to be joined with a command's own.
std::vector<OptionSpec> TaskAndEstimatorOptions();

// The task entry the options name (noise default uniform), `where` "--task".
TaskEntry TaskEntryFromOptions(const ParsedArgs& parsed);
// The estimator entry (a name, or `none`), `where` "--estimator".
EstimatorEntry EstimatorEntryFromOptions(const ParsedArgs& parsed);

}  // namespace bb::cli

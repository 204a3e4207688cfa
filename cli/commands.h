// The beliefbench commands. Each takes the arguments after its name, prints to stdout, returns
// an exit status (exit_codes.h) and lets InputError propagate to main(), which prints it.
#pragma once

#include <string>
#include <vector>

#include "bb/suites/work_group.h"

namespace bb::cli {

// `group`: the MPI job this process is a rank of (nullptr: a single process); see run_command.cc.
int RunCommand(const std::vector<std::string>& args, WorkGroup* group);
int EstimateCommand(const std::vector<std::string>& args);
int ListCommand(const std::vector<std::string>& args);
int FalsifyCommand(const std::vector<std::string>& args);
int FitGainCommand(const std::vector<std::string>& args);
int SimulateCommand(const std::vector<std::string>& args);
int TrainCommand(const std::vector<std::string>& args);
int EvalCommand(const std::vector<std::string>& args);
int ReportCommand(const std::vector<std::string>& args);
int SparseCommand(const std::vector<std::string>& args);

}  // namespace bb::cli

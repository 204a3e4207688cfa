#include "input_files.h"

namespace bb::cli {

void AddInputFiles(const RawParams& params, std::vector<std::filesystem::path>& inputs) {
  for (const auto& [name, value] : params) {
    std::error_code ec;
    if (!value.empty() && std::filesystem::is_regular_file(value, ec)) inputs.emplace_back(value);
  }
}

std::vector<std::filesystem::path> SuiteInputFiles(const Suite& suite) {
  std::vector<std::filesystem::path> inputs = {suite.file};
  for (const ScenarioEntry& entry : suite.scenarios) {
    AddInputFiles(entry.params, inputs);
    AddInputFiles(entry.noise_params, inputs);
  }
  for (const TaskEntry& entry : suite.tasks) {
    AddInputFiles(entry.params, inputs);
    AddInputFiles(entry.noise_params, inputs);
  }
  for (const EstimatorEntry& entry : suite.estimators) AddInputFiles(entry.params, inputs);
  return inputs;
}

}  // namespace bb::cli

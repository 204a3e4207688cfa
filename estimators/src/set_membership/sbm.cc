// Registration of sbm: parameters, their validation and the factory (docs/estimators/sbm.md).
#include "bb/estimators/set_membership/sbm.h"

#include <fmt/format.h>

#include <memory>
#include <string>

#include "bb/core/error.h"
#include "bb/estimators/set_membership/sbm_gain.h"
#include "fixed_size_instance.h"
#include "sbm_estimator.h"

namespace bb {
namespace {

using sbm_internal::SbmEstimatorT;
using sbm_internal::SbmOptions;

constexpr const char* kWhere = "estimator sbm";

std::string Field(const char* name) { return fmt::format("{}: {}", kWhere, name); }

// A gain read from a file must fit the model.
void CheckGainShape(const GainFile& file, const std::string& path, const SystemModel& model) {
  if (file.gain.rows() != model.state_dim() || file.gain.cols() != model.obs_dim()) {
    throw InputError(
        path + ": gain",
        fmt::format("is {} x {}; this model needs {} x {} (state_dim x obs_dim)", file.gain.rows(),
                    file.gain.cols(), model.state_dim(), model.obs_dim()));
  }
}

SbmOptions MakeOptions(const SystemModel& model, const ParamValues& params) {
  SbmOptions options;
  options.eta = params.GetDouble("eta");
  // The declared range [0, kSbmMaxEta] holds 0 (optimal) and the fixed etas; a ParamSpec range
  // is one interval, so the gap (0, kSbmMinEta) is refused here, with the same rule as fit-gain.
  if (!IsAcceptedSbmEta(options.eta)) {
    throw InputError(Field("eta"),
                     fmt::format("{} is neither 0 (the per-step optimal eta) nor in [{}, {}]",
                                 params.values().at("eta"), kSbmMinEta, kSbmMaxEta));
  }
  const std::string& gain = params.GetString("gain");
  const std::string& matrix = params.GetString("gain_matrix");
  const std::string& path = params.GetString("gain_file");
  if (gain == "optimal") {
    if (!matrix.empty()) throw InputError(Field("gain_matrix"), "is only used with gain: fixed");
    if (!path.empty()) {
      throw InputError(Field("gain_file"), "is only used with gain: fixed or gain: learned");
    }
    return options;
  }
  options.fixed_gain = true;
  if (gain == "fixed") {
    if (matrix.empty() == path.empty()) {
      throw InputError(Field("gain"), "fixed needs exactly one of gain_matrix and gain_file");
    }
    if (!matrix.empty()) {
      options.gain =
          ParseGainMatrix(matrix, model.state_dim(), model.obs_dim(), Field("gain_matrix"));
    } else {
      const GainFile file = ReadGainFile(path);
      CheckGainShape(file, path, model);
      options.gain = file.gain;  // the file's eta is not used: `eta` decides (see the docs)
    }
    return options;
  }
  // learned: K and eta as learned.
  if (path.empty()) throw InputError(Field("gain"), "learned needs gain_file (from fit-gain)");
  if (!matrix.empty()) {
    throw InputError(Field("gain_matrix"),
                     "is only used with gain: fixed (learned reads gain_file)");
  }
  const GainFile file = ReadGainFile(path);
  CheckGainShape(file, path, model);
  if (!file.training) {
    throw InputError(path + ": training",
                     "missing: not a learned gain (use gain: fixed for a hand-written one)");
  }
  if (options.eta != kSbmOptimalEta && options.eta != file.eta) {
    throw InputError(
        Field("eta"),
        fmt::format("{} differs from the eta the gain was learned with ({}, {}); "
                    "leave eta at 0 or use gain: fixed with gain_file to combine "
                    "the learned K with another eta",
                    options.eta,
                    file.eta == kSbmOptimalEta ? "optimal" : fmt::format("{}", file.eta), path));
  }
  options.eta = file.eta;
  options.gain = file.gain;
  return options;
}

}  // namespace

void RegisterSbm(Registry& registry) {
  EstimatorInfo info;
  info.name = "sbm";
  info.description =
      "SBRL's gain-and-eta set-membership update (corrected): guaranteed for any gain; optimal, "
      "fixed or learned gain";
  info.guarantee = Guarantee::kGuaranteed;
  info.accepts_nonlinear = true;
  info.params = {
      ParamSpec::Choice("gain", "optimal", {"optimal", "fixed", "learned"},
                        "K: per-step minimum-trace, fixed (gain_matrix or gain_file), or learned "
                        "(gain_file from fit-gain, with its eta)"),
      ParamSpec::Double("eta", kSbmOptimalEta, 0, kSbmMaxEta,
                        "eta of (1-eta)^-1 (I-KC)P(I-KC)^T + eta^-1 K R K^T; 0 = per-step "
                        "minimum-trace eta, else at least 1e-06"),
      ParamSpec::Text("gain_matrix", "",
                      "gain: fixed: K (state_dim x obs_dim) row-major, e.g. \"0.5,0.1;0.2,0.3\""),
      ParamSpec::Text("gain_file", "",
                      "gain: fixed or learned: gain file (docs/file-formats.md), relative to the "
                      "working directory"),
      set_membership_internal::ImplParam(),
  };
  info.factory = [](const SystemModel& model,
                    const ParamValues& params) -> std::unique_ptr<Estimator> {
    const SbmOptions options = MakeOptions(model, params);
    return set_membership_internal::MakeInstance<SbmEstimatorT>("sbm", model, options,
                                                                params.GetString("impl"));
  };
  registry.Add(std::move(info));
}

}  // namespace bb

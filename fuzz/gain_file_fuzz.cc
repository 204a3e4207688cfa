// libFuzzer target: the sbm gain file reader (ParseGainFile,
// bb/estimators/set_membership/sbm_gain.h). An accepted file must hold a non-empty finite gain
// and an accepted eta, and must survive the writer: FormatGainFile, read back, gives the same
// gain and eta bit for bit (the file format's promise, docs/file-formats.md).
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bb/core/linalg.h"
#include "bb/estimators/set_membership/sbm.h"
#include "bb/estimators/set_membership/sbm_gain.h"
#include "fuzz_check.h"

namespace {

bool SameBits(const bb::Mat& a, const bb::Mat& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(a.data()[i]) != std::bit_cast<std::uint64_t>(b.data()[i])) {
      return false;
    }
  }
  return true;
}

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool SameTraining(const bb::GainTraining& a, const bb::GainTraining& b) {
  return a.generator == b.generator && a.scenario == b.scenario &&
         a.scenario_params == b.scenario_params && a.noise == b.noise &&
         a.noise_params == b.noise_params &&
         SameBits(a.missing_probability, b.missing_probability) && a.trials == b.trials &&
         a.steps == b.steps && a.seed == b.seed && a.algorithm == b.algorithm &&
         a.max_evaluations == b.max_evaluations && a.evaluations == b.evaluations &&
         SameBits(a.initial_objective, b.initial_objective) && SameBits(a.objective, b.objective) &&
         SameBits(a.optimal_objective, b.optimal_objective);
}

void CheckGainFile(const bb::GainFile& file) {
  using bb::fuzz::Check;
  Check(file.gain.size() > 0, "empty gain");
  Check(bb::AllFinite(file.gain), "gain not finite");
  Check(bb::IsAcceptedSbmEta(file.eta), "eta not accepted");
  bb::GainFile again;
  try {
    again = bb::ParseGainFile(bb::FormatGainFile(file), "round-trip");
  } catch (const bb::InputError& e) {
    bb::fuzz::Finding(std::string("FormatGainFile wrote a file the reader refuses: ") + e.what());
  }
  Check(SameBits(again.gain, file.gain), "the gain changes through FormatGainFile");
  Check(SameBits(again.eta, file.eta), "eta changes through FormatGainFile");
  Check(again.training.has_value() == file.training.has_value(),
        "training lost through FormatGainFile");
  Check(!file.training || SameTraining(*again.training, *file.training),
        "training changes through FormatGainFile");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = bb::fuzz::Text(data, size);
  bb::fuzz::AcceptsOrRejectsCleanly(
      [&] { CheckGainFile(bb::ParseGainFile(text, bb::fuzz::kWhere)); });
  return 0;
}

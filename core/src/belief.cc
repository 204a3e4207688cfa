#include "bb/core/belief.h"

namespace bb {

std::string_view ToString(Guarantee guarantee) {
  switch (guarantee) {
    case Guarantee::kGuaranteed:
      return "guaranteed";
    case Guarantee::kConfidence:
      return "confidence";
  }
  return "unknown";
}

std::string_view ToString(BeliefForm form) {
  switch (form) {
    case BeliefForm::kSet:
      return "set";
    case BeliefForm::kGaussian:
      return "gaussian";
    case BeliefForm::kParticle:
      return "particle";
  }
  return "unknown";
}

}  // namespace bb

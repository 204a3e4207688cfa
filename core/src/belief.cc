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

}  // namespace bb

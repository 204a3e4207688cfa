#include "bb/policies/learned_input.h"

#include <fmt/format.h>

#include <stdexcept>

namespace bb {

void WriteLearnedInput(FeatureKind kind, const VecRef& features, const ControlContext& context,
                       Eigen::Ref<Vec> out) {
  const Eigen::Index f = features.size();
  if (out.size() != LearnedInputDim(static_cast<int>(f)) || context.target.size() != 2) {
    throw std::invalid_argument(
        fmt::format("WriteLearnedInput: {} features, {} outputs, a target of {} entries", f,
                    out.size(), context.target.size()));
  }
  const int position = kind == FeatureKind::kObservation ? context.layout.observed_position
                                                         : context.layout.position;
  if (position + 2 > f) {
    throw std::invalid_argument(
        fmt::format("WriteLearnedInput: position {} lies outside {} features", position, f));
  }
  out.head(f) = features;
  if (position >= 0) {
    out.tail(2) = context.target - features.segment(position, 2);
  } else {
    out.tail(2) = context.target;
  }
}

}  // namespace bb

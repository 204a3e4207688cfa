// What an estimator believes about x_t: a set, and what kind of guarantee it carries.
#pragma once

#include <string_view>

#include "bb/core/ellipsoid.h"

namespace bb {

enum class Guarantee {
  kGuaranteed,  // the set contains the true state whenever the noise respects its bounds
  kConfidence,  // a confidence set at level `level` under the estimator's own noise model
};

std::string_view ToString(Guarantee guarantee);

struct Belief {
  Ellipsoid set;
  Guarantee guarantee = Guarantee::kGuaranteed;
  double level = 1.0;  // coverage level; 1 for guaranteed sets
};

}  // namespace bb

// A registry holding only some estimator families, so that a test sees those estimators without
// the other built-ins.
#pragma once

#include "bb/estimators/registry.h"

namespace bb::testing {

// The registry filled by Registers... (RegisterSmEllipsoid and the like), in that order; built
// once per distinct list, on first use.
template <auto... Registers>
const Registry& RegistryOf() {
  static const Registry registry = [] {
    Registry r;
    (Registers(r), ...);
    return r;
  }();
  return registry;
}

}  // namespace bb::testing

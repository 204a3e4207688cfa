// Checking a parsed suite against the registries before anything runs.
#pragma once

#include "bb/estimators/registry.h"
#include "bb/suites/suite.h"

namespace bb {

// Every scenario type, noise generator and estimator type must exist and every parameter must
// parse and lie in its declared range (InputError naming the entry: "suite.yaml:
// scenarios[0].params: unknown parameter 'dtt' (valid: dt, ...)"). Each scenario and noise
// generator is then built once, and each estimator is created once on each scenario's model, so
// that an impossible combination is reported here, naming both entries, rather than in the run.
void ValidateSuite(const Suite& suite, const Registry& registry = BuiltinRegistry());

}  // namespace bb

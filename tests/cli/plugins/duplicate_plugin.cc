// A test plugin that registers an estimator under a name the host already has ("kf"): the host
// must refuse it with a one-line error naming the file.
#include <memory>

#include "bb/estimators/plugin.h"
#include "bb/estimators/registry.h"

namespace {

void RegisterDuplicate(bb::PluginContext& context) {
  bb::EstimatorInfo copy = context.estimators.Info("kf");
  context.estimators.Add(std::move(copy));
}

}  // namespace

BB_PLUGIN_ENTRY_POINT(RegisterDuplicate)

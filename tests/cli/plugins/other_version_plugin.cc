// A test plugin as another beliefbench release would build it: its descriptor names version
// 0.0.1. The host must refuse it before calling its registration, naming both versions.
#include <cstdlib>

#include "bb/estimators/plugin.h"

extern "C" __attribute__((visibility("default"))) const BbPluginAbi* bb_plugin_abi_descriptor() {
  static const BbPluginAbi descriptor = {"0.0.1", BB_PLUGIN_TOOLCHAIN};
  return &descriptor;
}

// Reaching it is a bug of the host's check: fail loudly.
extern "C" __attribute__((visibility("default"))) int bb_plugin_register(const BbPluginHost*) {
  std::abort();
}

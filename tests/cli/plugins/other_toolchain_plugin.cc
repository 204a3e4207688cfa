// A test plugin of this beliefbench version built by another toolchain: its descriptor carries
// the right version but another toolchain string. The host must refuse it before calling its
// registration.
#include <cstdlib>

#include "bb/estimators/plugin.h"

extern "C" __attribute__((visibility("default"))) const BbPluginAbi* bb_plugin_abi_descriptor() {
  static const BbPluginAbi descriptor = {BB_PLUGIN_BELIEFBENCH_VERSION,
                                         "GCC 4.8.5, libstdc++ 20150623 cxx11-abi 0, C++ 201103L"};
  return &descriptor;
}

// Reaching it is a bug of the host's check: fail loudly.
extern "C" __attribute__((visibility("default"))) int bb_plugin_register(const BbPluginHost*) {
  std::abort();
}

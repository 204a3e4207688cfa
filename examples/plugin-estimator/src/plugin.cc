// The plugin's entry point: `beliefbench --plugin libbb_interval_box.so` calls it with the host's
// registries after checking that this library was built against the same beliefbench.
#include "bb/estimators/plugin.h"

#include "interval_box/interval_box.h"

namespace {

void RegisterPlugin(bb::PluginContext& context) {
  interval_box::RegisterIntervalBox(context.estimators);
}

}  // namespace

BB_PLUGIN_ENTRY_POINT(RegisterPlugin)

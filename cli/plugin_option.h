// The global option --plugin LIB.so: repeatable, accepted before the command name and among the
// command's options. The plugins load into the registries every command reads
// (BuiltinRegistry(), BuiltinPolicyRegistry()) before the command runs.
#pragma once

#include <string>
#include <vector>

namespace bb::cli {

// Removes every "--plugin PATH" and "--plugin=PATH" from `args` (none after a "--", which ends the
// options) and returns the paths in order. InputError when one has no value.
std::vector<std::string> TakePluginOptions(std::vector<std::string>& args);

// Loads the plugins, in order, into the process registries (plugin_loader.h), and remembers them.
void LoadPlugins(const std::vector<std::string>& paths);

// The plugins loaded so far, as absolute paths: replay commands repeat them, so that a pasted
// command finds the plugin's estimators from any folder.
const std::vector<std::string>& LoadedPluginPaths();

}  // namespace bb::cli

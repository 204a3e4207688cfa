// Loads a plugin shared library (bb/estimators/plugin.h) into the given registries: dlopen, the
// descriptor compared with this build's, then the plugin's bb_plugin_register. Every failure is
// an InputError naming the file: a missing file, a dlopen error, a library without the entry
// points, a plugin built against another beliefbench version or toolchain (both named), a
// registration that failed (a name already taken, an exception of the plugin).
#pragma once

#include <string>

namespace bb {

class Registry;
class PolicyRegistry;

// The library stays loaded for the rest of the process (never dlclose'd): the registries hold
// factories whose code lives in it. `where` starts every message ("--plugin lib.so" on the
// command line).
void LoadPlugin(const std::string& path, Registry& estimators, PolicyRegistry& policies,
                const std::string& where);

}  // namespace bb

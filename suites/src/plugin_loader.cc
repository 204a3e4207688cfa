#include "bb/suites/plugin_loader.h"

#include <dlfcn.h>
#include <fmt/format.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "bb/core/error.h"
#include "bb/core/quote.h"
#include "bb/estimators/plugin.h"

namespace bb {
namespace {

using AbiFunction = const BbPluginAbi* (*)();
using RegisterFunction = int (*)(const BbPluginHost*);

// This build's descriptor, expanded here so that it describes the host.
const BbPluginAbi& HostAbi() {
  static const BbPluginAbi abi = {BB_PLUGIN_BELIEFBENCH_VERSION, BB_PLUGIN_TOOLCHAIN};
  return abi;
}

// dlsym returns a data pointer; POSIX guarantees it converts to a function pointer.
template <typename Function>
Function LookUp(void* handle, const char* symbol) {
  void* address = dlsym(handle, symbol);
  Function function = nullptr;
  static_assert(sizeof(function) == sizeof(address));
  std::memcpy(&function, &address, sizeof(function));
  return function;
}

std::string DlError() {
  const char* text = dlerror();
  return text == nullptr ? std::string("unknown dlopen error") : std::string(text);
}

}  // namespace

void LoadPlugin(const std::string& path, Registry& estimators, PolicyRegistry& policies,
                const std::string& where) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw InputError(where,
                     std::filesystem::exists(path, error) ? "not a regular file" : "no such file");
  }
  // An absolute path: dlopen would search the library path for a bare file name instead of the
  // current folder.
  const std::string absolute = std::filesystem::absolute(path).string();
  // RTLD_LOCAL: the plugin's own copies of the beliefbench code it links (the estimator API,
  // core) stay private to it and never interpose on a second plugin's.
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) throw InputError(where, fmt::format("cannot load: {}", DlError()));

  const auto abi_function = LookUp<AbiFunction>(handle, BB_PLUGIN_ABI_SYMBOL);
  const auto register_function = LookUp<RegisterFunction>(handle, BB_PLUGIN_REGISTER_SYMBOL);
  if (abi_function == nullptr || register_function == nullptr) {
    dlclose(handle);
    throw InputError(where, fmt::format("not a beliefbench plugin: no {} entry point (a plugin "
                                        "defines both {} and {} with BB_PLUGIN_ENTRY_POINT)",
                                        abi_function == nullptr ? BB_PLUGIN_ABI_SYMBOL
                                                                : BB_PLUGIN_REGISTER_SYMBOL,
                                        BB_PLUGIN_ABI_SYMBOL, BB_PLUGIN_REGISTER_SYMBOL));
  }
  const BbPluginAbi* plugin_abi = abi_function();
  const BbPluginAbi& host_abi = HostAbi();
  if (plugin_abi == nullptr || plugin_abi->beliefbench_version == nullptr ||
      plugin_abi->toolchain == nullptr) {
    dlclose(handle);
    throw InputError(where, "not a beliefbench plugin: its descriptor is empty");
  }
  if (!plugin_detail::SameAbi(*plugin_abi, host_abi)) {
    const std::string plugin_version = plugin_abi->beliefbench_version;
    const std::string plugin_toolchain = plugin_abi->toolchain;
    dlclose(handle);
    throw InputError(
        where,
        fmt::format("built for beliefbench {} ({}), but this is beliefbench {} ({}); "
                    "rebuild the plugin against this installation",
                    OneLineMessage(plugin_version, 100), OneLineMessage(plugin_toolchain, 300),
                    host_abi.beliefbench_version, host_abi.toolchain));
  }
  // Past this point the library stays loaded even on failure: whatever it registered before it
  // failed holds factories in it (the command stops anyway).
  std::array<char, 512> message{};
  const BbPluginHost host = {&host_abi, &estimators, &policies, message.data(), message.size()};
  if (register_function(&host) != 0) {
    throw InputError(where, fmt::format("registration failed: {}",
                                        message[0] == '\0' ? std::string("no reason given")
                                                           : OneLineMessage(message.data(), 400)));
  }
}

}  // namespace bb

#include "plugin_option.h"

#include <fmt/format.h>

#include <filesystem>

#include "bb/core/error.h"
#include "bb/estimators/registry.h"
#include "bb/policies/registry.h"
#include "bb/suites/plugin_loader.h"

namespace bb::cli {
namespace {

std::vector<std::string>& Loaded() {
  static std::vector<std::string> paths;
  return paths;
}

}  // namespace

std::vector<std::string> TakePluginOptions(std::vector<std::string>& args) {
  static const std::string kOption = "--plugin";
  std::vector<std::string> paths;
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      kept.insert(kept.end(), args.begin() + static_cast<std::ptrdiff_t>(i), args.end());
      break;
    }
    std::string value;
    if (arg == kOption) {
      if (i + 1 == args.size()) throw InputError(kOption, "needs a value (a plugin library)");
      value = args[++i];
    } else if (arg.rfind(kOption + "=", 0) == 0) {
      value = arg.substr(kOption.size() + 1);
    } else {
      kept.push_back(arg);
      continue;
    }
    if (value.empty()) throw InputError(kOption, "empty value");
    paths.push_back(std::move(value));
  }
  args = std::move(kept);
  return paths;
}

void LoadPlugins(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    LoadPlugin(path, PluginHostRegistry(), PluginHostPolicyRegistry(),
               fmt::format("--plugin {}", path));
    Loaded().push_back(std::filesystem::absolute(path).string());
  }
}

const std::vector<std::string>& LoadedPluginPaths() { return Loaded(); }

}  // namespace bb::cli

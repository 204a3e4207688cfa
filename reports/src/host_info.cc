#include "bb/reports/host_info.h"

#include <fmt/format.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
#include <thread>

#include "bb/core/instruction_set.h"

namespace bb {

HostInfo CurrentHost() {
  HostInfo host;
  std::array<char, 256> name{};
  if (::gethostname(name.data(), name.size() - 1) == 0) host.hostname = name.data();
  struct utsname uts {};
  if (::uname(&uts) == 0) host.os = fmt::format("{} {} {}", uts.sysname, uts.release, uts.machine);
  host.cpus = std::thread::hardware_concurrency();
#if defined(__clang__)
  host.compiler =
      fmt::format("clang {}.{}.{}", __clang_major__, __clang_minor__, __clang_patchlevel__);
#elif defined(__GNUC__)
  host.compiler = fmt::format("gcc {}.{}.{}", __GNUC__, __GNUC_MINOR__, __GNUC_PATCHLEVEL__);
#else
  host.compiler = "unknown";
#endif
  host.instruction_set = InstructionSet();
  return host;
}

std::string UtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

}  // namespace bb

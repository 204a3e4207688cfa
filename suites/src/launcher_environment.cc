#include "launcher_environment.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace bb::suites_internal {
namespace {

bool Set(const char* name) { return std::getenv(name) != nullptr; }

// The variable's value as a non-negative int, -1 when it is absent or not one (a launcher's
// variable that cannot be read says nothing).
int NonNegativeInt(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr) return -1;
  try {
    const int value = std::stoi(text);
    return value >= 0 ? value : -1;
  } catch (const std::exception&) {
    return -1;
  }
}

int PositiveInt(const char* name) { return std::max(NonNegativeInt(name), 0); }

}  // namespace

bool StartedByMpiLauncher() {
  return Set("OMPI_COMM_WORLD_SIZE") || Set("PMI_SIZE") || Set("PMIX_RANK");
}

int LauncherProcessCount() {
  const int open_mpi = PositiveInt("OMPI_COMM_WORLD_SIZE");
  return open_mpi > 0 ? open_mpi : PositiveInt("PMI_SIZE");
}

int LauncherRank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    const int rank = NonNegativeInt(name);
    if (rank >= 0) return rank;
  }
  return -1;
}

}  // namespace bb::suites_internal

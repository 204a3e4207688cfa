// JoinLaunchedWorkGroup for a build without MPI: every run is a single process.
#include <fmt/format.h>

#include "bb/core/error.h"
#include "bb/suites/work_group.h"
#include "launcher_environment.h"

namespace bb {

std::unique_ptr<WorkGroup> JoinLaunchedWorkGroup() {
  const int processes = suites_internal::LauncherProcessCount();
  if (processes > 1) {
    throw InputError(
        "mpirun", fmt::format("this beliefbench was built without MPI, so each of the {} "
                              "processes would run the whole suite; rebuild with "
                              "libopenmpi-dev installed (cmake -DBB_MPI=ON) or run without mpirun",
                              processes));
  }
  return nullptr;
}

bool HasMpi() { return false; }

}  // namespace bb

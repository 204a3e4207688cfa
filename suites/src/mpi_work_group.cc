// WorkGroup over MPI's collectives on MPI_COMM_WORLD (the build's BB_MPI path).
#include <mpi.h>

#include <cstdlib>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "bb/suites/work_group.h"
#include "launcher_environment.h"

namespace bb {
namespace {

void Check(int code, const char* call) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  throw std::runtime_error(std::string(call) + " failed: " + std::string(text, length));
}

int CountOf(std::size_t bytes) {
  // MPI's counts are int: a gather of more than 2 GiB would need chunks. A block's outcomes are
  // a few MB (docs/scaling.md), so this is a limit no suite reaches, checked rather than assumed.
  if (bytes > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("an MPI message of more than 2 GiB (" + std::to_string(bytes) +
                             " bytes): use more, smaller blocks");
  }
  return static_cast<int>(bytes);
}

class MpiWorkGroup final : public WorkGroup {
 public:
  MpiWorkGroup() {
    // Only the thread that calls RunSuite talks to MPI, between the blocks the workers run.
    int provided = 0;
    Check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    // Errors come back as codes (and then exceptions) rather than aborting the job silently.
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    Check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    Check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
    CheckAgainstLauncher();
  }
  ~MpiWorkGroup() override { MPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  std::vector<std::string> GatherToRoot(const std::string& bytes) override {
    const int count = CountOf(bytes.size());
    std::vector<int> counts(is_root() ? static_cast<std::size_t>(size_) : 0);
    Check(MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD),
          "MPI_Gather");
    std::vector<int> offsets(counts.size());
    std::size_t total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      offsets[r] = CountOf(total);
      total += static_cast<std::size_t>(counts[r]);
    }
    std::string all(is_root() ? static_cast<std::size_t>(CountOf(total)) : 0, '\0');
    Check(MPI_Gatherv(bytes.data(), count, MPI_BYTE, all.data(), counts.data(), offsets.data(),
                      MPI_BYTE, 0, MPI_COMM_WORLD),
          "MPI_Gatherv");
    std::vector<std::string> parts;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      parts.push_back(
          all.substr(static_cast<std::size_t>(offsets[r]), static_cast<std::size_t>(counts[r])));
    }
    return parts;
  }

  std::string BroadcastFromRoot(const std::string& bytes) override {
    int count = is_root() ? CountOf(bytes.size()) : 0;
    Check(MPI_Bcast(&count, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string out = is_root() ? bytes : std::string(static_cast<std::size_t>(count), '\0');
    Check(MPI_Bcast(out.data(), count, MPI_BYTE, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return out;
  }

  int MaxOverRanks(int value) override {
    int result = 0;
    Check(MPI_Allreduce(&value, &result, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD), "MPI_Allreduce");
    return result;
  }

 private:
  // A library that exports stub MPI functions (the sequential MUMPS does) and comes first in the
  // link order makes every rank rank 0 of the job; running on like that would have each rank
  // write the results. The launcher's own numbering tells.
  void CheckAgainstLauncher() const {
    const int launcher_rank = suites_internal::LauncherRank();
    const int launcher_size = suites_internal::LauncherProcessCount();
    if ((launcher_rank >= 0 && launcher_rank != rank_) ||
        (launcher_size > 0 && launcher_size != size_)) {
      throw std::runtime_error(
          "MPI says this is rank " + std::to_string(rank_) + " of " + std::to_string(size_) +
          " but the launcher started rank " + std::to_string(launcher_rank) + " of " +
          std::to_string(launcher_size) +
          ": the MPI calls are bound to another library's stubs (link libmpi first)");
    }
  }

  int rank_ = 0;
  int size_ = 1;
};

}  // namespace

std::unique_ptr<WorkGroup> JoinLaunchedWorkGroup() {
  if (!suites_internal::StartedByMpiLauncher()) return nullptr;
  return std::make_unique<MpiWorkGroup>();
}

bool HasMpi() { return true; }

}  // namespace bb

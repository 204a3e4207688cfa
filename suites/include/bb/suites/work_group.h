// The processes a suite run is spread over: one process, or the ranks of an MPI job.
//
// The runner deals work items to the ranks block by block and gathers their outcomes on rank 0,
// which alone merges, writes and prints (runner.h). This interface is all the runner knows of
// MPI, so the suites library builds and runs without it; the MPI implementation is
// mpi_work_group.cc, compiled when the build finds MPI (BB_MPI).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace bb {

class WorkGroup {
 public:
  virtual ~WorkGroup() = default;
  WorkGroup() = default;
  WorkGroup(const WorkGroup&) = delete;
  WorkGroup& operator=(const WorkGroup&) = delete;

  virtual int rank() const = 0;  // 0 .. size() - 1; rank 0 merges, writes and prints
  virtual int size() const = 0;
  bool is_root() const { return rank() == 0; }

  // Collective: every rank sends `bytes`; rank 0 gets every rank's bytes, indexed by rank (its
  // own included), the others an empty vector.
  virtual std::vector<std::string> GatherToRoot(const std::string& bytes) = 0;
  // Collective: rank 0's `bytes` on every rank (the argument is ignored elsewhere).
  virtual std::string BroadcastFromRoot(const std::string& bytes) = 0;
  // Collective: the largest of the ranks' values (a stop flag, an exit status).
  virtual int MaxOverRanks(int value) = 0;
};

// Joins the MPI job this process was started in, when an MPI launcher started it (mpirun,
// mpiexec, srun: their environment variables say so) and the build has MPI: MPI is initialised
// here and finalised when the group is destroyed, so main() holds it for the process's life.
// Returns nullptr otherwise (a single process, the runner's usual path). Throws InputError when a
// launcher started several processes but the build has no MPI, since each copy would run the
// whole suite.
std::unique_ptr<WorkGroup> JoinLaunchedWorkGroup();

// True when this build can distribute a run over MPI ranks.
bool HasMpi();

}  // namespace bb

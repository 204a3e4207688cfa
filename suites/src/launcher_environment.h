// Whether an MPI launcher started this process, read from the variables launchers set.
#pragma once

namespace bb::suites_internal {

// True when the environment of an MPI launcher is present: Open MPI's mpirun/mpiexec
// (OMPI_COMM_WORLD_SIZE), a PMI launcher such as MPICH's Hydra or Slurm's srun --mpi=pmi2
// (PMI_SIZE), or a PMIx one such as srun --mpi=pmix (PMIX_RANK).
bool StartedByMpiLauncher();

// The number of processes the launcher started (OMPI_COMM_WORLD_SIZE or PMI_SIZE), 0 when the
// environment does not say.
int LauncherProcessCount();

// This process's rank as the launcher numbered it (OMPI_COMM_WORLD_RANK, PMI_RANK or
// PMIX_RANK), -1 when the environment does not say.
int LauncherRank();

}  // namespace bb::suites_internal

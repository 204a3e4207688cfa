# The beliefbench executable: one file per command, each a thin layer over the libraries. Lands in
# build/bin via CMAKE_RUNTIME_OUTPUT_DIRECTORY.
add_executable(beliefbench
  args.cc
  closed_loop_options.cc
  closed_loop_text.cc
  estimate_command.cc
  eval_command.cc
  falsify_command.cc
  falsify_results.cc
  fit_gain_command.cc
  input_files.cc
  list_command.cc
  main.cc
  param_option.cc
  plugin_option.cc
  progress_option.cc
  report_command.cc
  resume_plan.cc
  run_command.cc
  signals.cc
  simulate_command.cc
  sparse_command.cc
  train_command.cc
  trajectory_csv.cc)
if(BB_MPI)
  # First on the link line, so that libmpi comes first among the shared libraries: the sequential
  # MUMPS under SDPA exports stubs of MPI_Init, MPI_Comm_rank, MPI_Finalize and MPI_Wtime, and the
  # dynamic linker binds each symbol to the first loaded library that defines it. With the stubs
  # first every rank would call itself rank 0 (mpi_work_group.cc checks the rank it is given).
  target_link_libraries(beliefbench PRIVATE MPI::MPI_CXX)
endif()
target_link_libraries(beliefbench PRIVATE bb::suites bb::sparse bb::reports bb::envs bb::estimators bb::core
                                          fmt::fmt yaml-cpp nlohmann_json::nlohmann_json
                                          ${CMAKE_DL_LIBS})
target_compile_options(beliefbench PRIVATE ${BB_WARNINGS})

# bb_bench: Google Benchmark microbenchmarks, one source per area. main.cc prints the target ratios
# (measured in the same run, so machine noise mostly cancels) after the usual benchmark output.
add_executable(bb_bench
  main.cc
  closed_loop_bench.cc
  constant_velocity_bench.cc
  dense_kf_bench.cc
  estimators_bench.cc
  outcome_archive_bench.cc
  ppo_bench.cc
  reference_bench.cc
  set_ops_bench.cc
  sets_bench.cc
  sparse_bench.cc
  trial_loop_bench.cc)
target_link_libraries(bb_bench PRIVATE bb::sparse bb::suites bb::policies bb::estimators bb::envs bb::core benchmark::benchmark fmt::fmt)
target_compile_options(bb_bench PRIVATE ${BB_WARNINGS})
# outcome_archive_bench.cc times the runner's MPI pieces (suites/src: block outcomes as bytes).
target_include_directories(bb_bench PRIVATE ${PROJECT_SOURCE_DIR}/suites/src)
# The trial-loop benchmarks read the default suite from the source tree.
target_compile_definitions(bb_bench PRIVATE BB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
